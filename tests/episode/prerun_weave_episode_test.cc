// The pre-run weave in an episode (guidance.prerun_weave_acceleration):
// the UAV flies the declared command through the pre-run and is back on
// its course and its path at the end of each whole period; off, the run is
// the paper's straight pre-run bit for bit.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode.h"

namespace avoidlab {
namespace {

class UavRecorder final : public EpisodeObserver {
 public:
  void OnStep(const EpisodeStep& step) override {
    closed_loop.push_back(step.closed_loop);
    uav.push_back(*step.uav);
    acceleration.push_back(step.acceleration);
  }
  std::vector<bool> closed_loop;
  std::vector<UavState> uav;
  std::vector<Eigen::Vector3d> acceleration;
};

TEST(PrerunWeaveEpisode, FliesTheCommandAndEndsOnTheStraightPath) {
  Config straight;
  straight.sim.belief = BeliefSource::kTruth;  // the same flight after it
  Config weave = straight;
  const double A = 2.0, T = 5.0;  // two whole periods in the 10 s pre-run
  weave.guidance.prerun_weave_acceleration = A;
  weave.guidance.prerun_weave_period = T;
  ASSERT_TRUE(weave.Validate().ok());
  UavRecorder a, b;
  ASSERT_EQ(RunEpisode(straight, 7, 0, &a).status, RunStatus::kOk);
  ASSERT_EQ(RunEpisode(weave, 7, 0, &b).status, RunStatus::kOk);
  const double dt = straight.sim.dt;
  const auto prerun = static_cast<std::size_t>(
      std::llround(straight.track.prerun_duration / dt));
  ASSERT_GT(b.uav.size(), prerun);
  double peak = 0.0;
  for (std::size_t k = 0; k < prerun; ++k) {
    ASSERT_FALSE(b.closed_loop[k]);
    const double t = static_cast<double>(k) * dt;
    EXPECT_NEAR(b.acceleration[k].y(),
                A * std::cos(2.0 * std::numbers::pi * t / T), 1e-12);
    EXPECT_EQ(b.acceleration[k].x(), 0.0);
    EXPECT_EQ(b.acceleration[k].z(), 0.0);
    EXPECT_EQ(a.acceleration[k], Eigen::Vector3d::Zero());
    // Process noise is keyed by the step: the same in both flights.
    const Eigen::Vector3d dx = b.uav[k].position - a.uav[k].position;
    EXPECT_NEAR(dx.x(), 0.0, 1e-9);
    EXPECT_NEAR(dx.z(), 0.0, 1e-9);
    peak = std::max(peak, dx.y());
  }
  // Lateral offset A (T / 2 pi)^2 (1 - cos), its peak 2 A (T / 2 pi)^2.
  // The command is held over each step, a weave started dt / 2 early: its
  // velocity runs A dt / 2 ahead, a drift of at most A dt t / 2 by time t.
  const double w = 2.0 * std::numbers::pi / T;
  const double drift = A * dt * straight.track.prerun_duration / 2.0;
  EXPECT_GT(peak, 2.0 * A / (w * w));
  EXPECT_LT(peak, 2.0 * A / (w * w) + drift);
  // At the end of the pre-run: the same velocity (the command sums to zero
  // over whole periods), and the path within that drift.
  const Eigen::Vector3d dv = b.uav[prerun].velocity - a.uav[prerun].velocity;
  EXPECT_LT(dv.norm(), 1e-9);
  const Eigen::Vector3d dx = b.uav[prerun].position - a.uav[prerun].position;
  EXPECT_LT(dx.norm(), 1.01 * drift) << dx.transpose();
}

TEST(PrerunWeaveEpisode, OffIsTheStraightPreRunBitForBit) {
  Config off;
  Config zero = off;
  zero.guidance.prerun_weave_acceleration = 0.0;
  zero.guidance.prerun_weave_period = 3.0;  // read only when A > 0
  for (int run = 0; run < 3; ++run) {
    UavRecorder a, b;
    RunEpisode(off, 11, run, &a);
    RunEpisode(zero, 11, run, &b);
    ASSERT_EQ(a.uav.size(), b.uav.size());
    for (std::size_t k = 0; k < a.uav.size(); ++k) {
      ASSERT_EQ(a.uav[k].position, b.uav[k].position) << "step " << k;
    }
  }
}

TEST(PrerunWeaveEpisode, AScriptedOwnshipRefusesIt) {
  Config c;
  c.scenario.family = EncounterFamily::kScripted;
  c.scenario.object_motion = ObjectMotion::kConstantVelocity;
  ASSERT_TRUE(c.Validate().ok()) << c.Validate().reason();
  c.guidance.prerun_weave_acceleration = 1.0;
  const Status s = c.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("guidance.prerun_weave_acceleration"),
            std::string::npos)
      << s.reason();
}

}  // namespace
}  // namespace avoidlab
