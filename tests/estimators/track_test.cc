// The track wrapper: pre-run averaging and re-initialisation (Steps 4-6,
// eq 20-21) and the moving-average smoothing of eq 27 (docs/NOTES.md §1.4).

#include "avoidlab/estimators/track.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "avoidlab/estimators/relative_ekf.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {
namespace {

// An estimator whose inertial estimate is set by the test, recording the
// re-initialisations it receives.
class FakeEstimator final : public Estimator {
 public:
  struct Log {
    std::vector<Eigen::Vector3d> reinit_points;
    int predicts = 0;
    int updates = 0;
  };
  explicit FakeEstimator(Log* log) : log_(log) {}

  std::string_view name() const override { return "fake"; }
  Status Initialize(const UavState&, const Bearing&, double) override {
    return Status::Ok();
  }
  Status Predict(const UavMotion&) override {
    ++log_->predicts;
    return Status::Ok();
  }
  Status Update(const UavState&, const Bearing&) override {
    ++log_->updates;
    return Status::Ok();
  }
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& point) override {
    log_->reinit_points.push_back(point);
    relative_ = point - uav.position;
    return Status::Ok();
  }
  Eigen::Vector3d InertialPosition(const UavState& uav) const override {
    return uav.position + relative_;
  }
  Eigen::Matrix3d InertialCovariance(const UavState&) const override {
    return Eigen::Matrix3d::Identity();
  }
  NativeEstimate Native() const override { return {}; }
  Eigen::Vector3d NativeOf(const UavState&,
                           const Eigen::Vector3d& object) const override {
    return object;
  }
  const Innovation& LastInnovation() const override { return innovation_; }

  void set_relative(const Eigen::Vector3d& r) { relative_ = r; }

 private:
  Log* log_;
  Innovation innovation_;
  Eigen::Vector3d relative_ = Eigen::Vector3d(100.0, 0.0, 0.0);
};

struct FakeTrack {
  explicit FakeTrack(const TrackOptions& options) {
    auto estimator = std::make_unique<FakeEstimator>(&log);
    fake = estimator.get();
    track = std::make_unique<Track>(std::move(estimator), options);
  }
  // Records an estimate whose inertial position is `p` (UAV at the origin).
  void RecordAt(const Eigen::Vector3d& p) {
    fake->set_relative(p);
    track->Record(UavState{});
  }
  FakeEstimator::Log log;
  FakeEstimator* fake = nullptr;
  std::unique_ptr<Track> track;
};

Eigen::Vector3d Point(int i) {
  return Eigen::Vector3d(100.0 + i, 2.0 * i - 7.0, 0.5 * i * i);
}

TEST(TrackOptionsTest, DefaultsAreValid) {
  EXPECT_TRUE(TrackOptions().Validate().ok());
}

TEST(TrackOptionsTest, ValidationNamesTheKeyAndRange) {
  TrackOptions window;
  window.smoothing_window = 0;
  Status s = window.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("track.smoothing_window"), std::string::npos)
      << s.reason();
  EXPECT_NE(s.reason().find("[1, 1000]"), std::string::npos) << s.reason();

  TrackOptions prerun;
  prerun.prerun_duration = -1.0;
  s = prerun.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("track.prerun_duration"), std::string::npos)
      << s.reason();
  EXPECT_NE(s.reason().find("[0, inf)"), std::string::npos) << s.reason();
}

TEST(TrackTest, CallsBeforeInitializeFailAndRecordIsIgnored) {
  FakeTrack t({});
  EXPECT_EQ(t.track->phase(), Track::Phase::kUninitialized);
  EXPECT_FALSE(t.track->initialized());
  EXPECT_FALSE(t.track->Predict({}).ok());
  EXPECT_FALSE(t.track->Update({}, {}).ok());
  t.RecordAt(Point(1));
  EXPECT_EQ(t.track->prerun_samples(), 0);
  EXPECT_TRUE(t.track->FinishPrerun({}).ok());
  EXPECT_EQ(t.track->phase(), Track::Phase::kUninitialized);
  EXPECT_EQ(t.log.predicts, 0);
}

TEST(TrackTest, PrerunAverageReinitialisesTheEstimator) {
  FakeTrack t({});
  ASSERT_TRUE(t.track->Initialize({}, {}, 100.0, /*in_prerun=*/true).ok());
  EXPECT_EQ(t.track->phase(), Track::Phase::kPrerun);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < 7; ++i) {
    t.RecordAt(Point(i));
    sum += Point(i);
  }
  EXPECT_EQ(t.track->prerun_samples(), 7);
  UavState end;
  end.position = Eigen::Vector3d(30.0, 1.0, -2.0);
  ASSERT_TRUE(t.track->FinishPrerun(end).ok());
  EXPECT_EQ(t.track->phase(), Track::Phase::kClosedLoop);
  ASSERT_EQ(t.log.reinit_points.size(), 1u);
  EXPECT_LT((t.log.reinit_points[0] - sum / 7.0).norm(), 1e-12);
  EXPECT_LT((t.track->Current(end) - sum / 7.0).norm(), 1e-12);
  // Before any closed-loop record, guidance sees the re-initialisation point.
  EXPECT_LT((t.track->Smoothed() - sum / 7.0).norm(), 1e-12);
  // The pre-run estimates do not leak into the smoothing window.
  t.RecordAt(Point(50));
  EXPECT_EQ(t.track->Smoothed(), Point(50));
}

// A moving-state estimator whose position and velocity are set by the test,
// recording the state it is restarted at.
class FakeMovingEstimator final : public Estimator {
 public:
  std::string_view name() const override { return "fake_moving"; }
  EstimatedState state() const override {
    return EstimatedState::kPositionVelocity;
  }
  Status Initialize(const UavState&, const Bearing&, double) override {
    return Status::Ok();
  }
  Status Predict(const UavMotion&) override { return Status::Ok(); }
  Status Update(const UavState&, const Bearing&) override {
    return Status::Ok();
  }
  Status Reinitialize(const UavState&, const Eigen::Vector3d&) override {
    ++position_only_restarts;
    return Status::Ok();
  }
  Status ReinitializeState(const UavState&, const Eigen::Vector3d& p,
                           const Eigen::Vector3d& v) override {
    restarts.push_back({p, v});
    position = p;
    velocity = v;
    return Status::Ok();
  }
  Eigen::Vector3d InertialPosition(const UavState&) const override {
    return position;
  }
  Eigen::Matrix3d InertialCovariance(const UavState&) const override {
    return Eigen::Matrix3d::Identity();
  }
  Eigen::Vector3d InertialVelocity(const UavState&) const override {
    return velocity;
  }
  NativeEstimate Native() const override { return {}; }
  Eigen::Vector3d NativeOf(const UavState&,
                           const Eigen::Vector3d& object) const override {
    return object;
  }
  const Innovation& LastInnovation() const override { return innovation_; }

  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> restarts;
  int position_only_restarts = 0;

 private:
  Innovation innovation_;
};

// A track of a FakeMovingEstimator: Step predicts over dt (not before the
// first estimate), then records the estimate (p, v).
struct FakeMovingTrack {
  explicit FakeMovingTrack(const TrackOptions& options) {
    auto owned = std::make_unique<FakeMovingEstimator>();
    fake = owned.get();
    track = std::make_unique<Track>(std::move(owned), options);
  }
  void Step(double dt, const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
    if (recorded++ > 0) {
      UavMotion motion;
      motion.dt = dt;
      ASSERT_TRUE(track->Predict(motion).ok());
    }
    fake->position = p;
    fake->velocity = v;
    track->Record({});
  }
  FakeMovingEstimator* fake = nullptr;
  std::unique_ptr<Track> track;
  int recorded = 0;
};

TEST(TrackTest, MovingStatePrerunEstimatesAreCarriedToTheEndByTheirVelocity) {
  auto owned = std::make_unique<FakeMovingEstimator>();
  FakeMovingEstimator* fake = owned.get();
  Track track(std::move(owned), {});
  ASSERT_TRUE(track.Initialize({}, {0.0, 0.0}, 100.0, true).ok());
  // Estimate i at t_i = 0.5 i: position P_i, velocity V_i; the restart's
  // point is the mean of P_i + V_i (T - t_i) with T = 2 s, its velocity
  // the last estimate's.
  const double dt = 0.5;
  Eigen::Vector3d expected = Eigen::Vector3d::Zero();
  const int n = 5;
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      UavMotion motion;
      motion.dt = dt;
      ASSERT_TRUE(track.Predict(motion).ok());
    }
    fake->position = Point(i);
    fake->velocity = Eigen::Vector3d(1.0 + i, -2.0, 0.25 * i);
    track.Record({});
    expected += Point(i) + fake->velocity * (dt * (n - 1) - dt * i);
  }
  expected /= n;
  const Eigen::Vector3d last_velocity = fake->velocity;
  ASSERT_TRUE(track.FinishPrerun({}).ok());
  ASSERT_EQ(fake->restarts.size(), 1u);
  EXPECT_EQ(fake->position_only_restarts, 0);
  EXPECT_TRUE(fake->restarts[0].first.isApprox(expected, 1e-12))
      << fake->restarts[0].first.transpose() << " vs " << expected.transpose();
  EXPECT_EQ(fake->restarts[0].second, last_velocity);
  EXPECT_EQ(track.Smoothed(), fake->restarts[0].first);
}

TEST(TrackTest, WithoutReinitialisationThePrerunOnlyEnds) {
  TrackOptions options;
  options.reinitialize = false;
  FakeTrack t(options);
  ASSERT_TRUE(t.track->Initialize({}, {}, 100.0, true).ok());
  for (int i = 0; i < 5; ++i) t.RecordAt(Point(i));
  ASSERT_TRUE(t.track->FinishPrerun({}).ok());
  EXPECT_EQ(t.track->phase(), Track::Phase::kClosedLoop);
  EXPECT_TRUE(t.log.reinit_points.empty());
  EXPECT_EQ(t.track->Smoothed(), Point(4));
}

TEST(TrackTest, LateFirstSightingStartsInClosedLoop) {
  FakeTrack t({});
  ASSERT_TRUE(t.track->Initialize({}, {}, 100.0, /*in_prerun=*/false).ok());
  EXPECT_EQ(t.track->phase(), Track::Phase::kClosedLoop);
  t.RecordAt(Point(3));
  t.RecordAt(Point(4));
  EXPECT_EQ(t.track->prerun_samples(), 0);
  EXPECT_LT((t.track->Smoothed() - 0.5 * (Point(3) + Point(4))).norm(), 1e-12);
  // FinishPrerun does nothing to a closed-loop track.
  ASSERT_TRUE(t.track->FinishPrerun({}).ok());
  EXPECT_TRUE(t.log.reinit_points.empty());
  EXPECT_LT((t.track->Smoothed() - 0.5 * (Point(3) + Point(4))).norm(), 1e-12);
}

TEST(TrackTest, SmoothedIsTheMeanOfTheLastNEstimates) {
  TrackOptions options;
  options.smoothing_window = 10;
  FakeTrack t(options);
  ASSERT_TRUE(t.track->Initialize({}, {}, 100.0, false).ok());
  for (int k = 0; k < 37; ++k) {
    t.RecordAt(Point(k));
    // eq 27 corrected (docs/NOTES.md §1.4): i = k - n + 1 ... k, fewer at the
    // start.
    const int first = std::max(0, k - 10 + 1);
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (int i = first; i <= k; ++i) mean += Point(i);
    mean /= (k - first + 1);
    EXPECT_LT((t.track->Smoothed() - mean).norm(), 1e-10 * mean.norm())
        << "k " << k;
  }
}

// smoothing_carries_velocity: an object moving at constant velocity, its
// estimates exact, is smoothed to where it is now, not (n - 1) / 2 steps
// behind; with changing velocities, each entry is carried by the latest.
TEST(TrackTest, SmoothingCarriedByTheVelocityDoesNotTrailAMovingObject) {
  for (const bool carries : {false, true}) {
    TrackOptions options;
    options.smoothing_window = 4;
    options.smoothing_carries_velocity = carries;
    FakeMovingTrack t(options);
    ASSERT_TRUE(t.track->Initialize({}, {0.0, 0.0}, 100.0, false).ok());
    const double dt = 0.5;
    const Eigen::Vector3d v(3.0, -1.0, 0.5);
    for (int k = 0; k < 9; ++k) {
      const Eigen::Vector3d now = Point(0) + v * (dt * k);
      t.Step(dt, now, v);
      const int n = std::min(k + 1, 4);
      const Eigen::Vector3d trail = v * (dt * (n - 1) / 2.0);
      const Eigen::Vector3d expected =
          carries ? now : Eigen::Vector3d(now - trail);
      EXPECT_LT((t.track->Smoothed() - expected).norm(),
                1e-12 * expected.norm())
          << "carries " << carries << ", k " << k;
    }
  }
  TrackOptions options;
  options.smoothing_window = 3;
  options.smoothing_carries_velocity = true;
  FakeMovingTrack t(options);
  ASSERT_TRUE(t.track->Initialize({}, {0.0, 0.0}, 100.0, false).ok());
  for (int k = 0; k < 3; ++k) {
    t.Step(2.0, Point(k), Eigen::Vector3d(k, 1.0, -k));
  }
  // Times 0, 2, 4; the latest velocity (2, 1, -2) carries each to t = 4.
  const Eigen::Vector3d v = t.fake->velocity;
  const Eigen::Vector3d expected =
      (Point(0) + 4.0 * v + Point(1) + 2.0 * v + Point(2)) / 3.0;
  EXPECT_LT((t.track->Smoothed() - expected).norm(), 1e-12 * expected.norm());
}

// A still-object state is smoothed by the plain mean either way.
TEST(TrackTest, SmoothingCarriesNoVelocityForAStillState) {
  TrackOptions options;
  options.smoothing_window = 10;
  options.smoothing_carries_velocity = true;
  FakeTrack t(options);
  ASSERT_TRUE(t.track->Initialize({}, {}, 100.0, false).ok());
  for (int k = 0; k < 3; ++k) t.RecordAt(Point(k));
  EXPECT_EQ(t.track->Smoothed(), (Point(0) + Point(1) + Point(2)) / 3.0);
}

TEST(TrackTest, WindowOfOneIsTheCurrentEstimate) {
  TrackOptions options;
  options.smoothing_window = 1;
  FakeTrack t(options);
  ASSERT_TRUE(t.track->Initialize({}, {}, 100.0, false).ok());
  for (int k = 0; k < 5; ++k) {
    t.RecordAt(Point(k));
    EXPECT_EQ(t.track->Smoothed(), t.track->Current(UavState{}));
  }
}

TEST(TrackTest, ForwardsPredictAndUpdate) {
  FakeTrack t({});
  ASSERT_TRUE(t.track->Initialize({}, {}, 100.0, true).ok());
  ASSERT_TRUE(t.track->Predict({}).ok());
  ASSERT_TRUE(t.track->Update({}, {}).ok());
  EXPECT_EQ(t.log.predicts, 1);
  EXPECT_EQ(t.log.updates, 1);
}

TEST(TrackTest, SphericalEkfPrerunReinitialisesAtTheAverageInertialPoint) {
  // The real pipeline: a noise-free 10 s pre-run of the spherical EKF, then
  // Steps 5-6 put the filter at the mean of the recorded F_I estimates.
  const Eigen::Vector3d object(380.0, 25.0, -15.0);
  TrackOptions options;
  Track track(std::make_unique<SphericalEkf>(EstimatorOptions{}), options);
  UavState uav;
  uav.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  auto bearing = [&] {
    const Eigen::Vector2d b = BearingOf<double>(object - uav.position);
    return Bearing{b(0), b(1)};
  };
  ASSERT_TRUE(track.Initialize(uav, bearing(), 0.7 * object.norm(), true).ok());
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  const double dt = 0.02;
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(track.Predict({uav, Eigen::Vector3d::Zero(), dt}).ok());
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), dt);
    ASSERT_TRUE(track.Update(uav, bearing()).ok());
    track.Record(uav);
    sum += track.Current(uav);
  }
  ASSERT_EQ(track.prerun_samples(), 500);
  ASSERT_TRUE(track.FinishPrerun(uav).ok());
  EXPECT_LT((track.Current(uav) - sum / 500.0).norm(), 1e-9);
  const SphericalEkf& ekf = static_cast<const SphericalEkf&>(track.estimator());
  EXPECT_EQ(ekf.Native().P, ekf.InitialCovariance());
}

}  // namespace
}  // namespace avoidlab
