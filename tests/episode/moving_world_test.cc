// The world's moving objects in an episode (docs/world.md): the truth the
// step view shows, the scripted ownship, the closest approach of a moving
// obstacle, and a still world bit for bit as before.

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/record/runs_csv.h"

namespace avoidlab {
namespace {

// The UAV and obstacle truth of every step.
class TruthRecorder final : public EpisodeObserver {
 public:
  void OnStep(const EpisodeStep& step) override {
    t.push_back(step.t);
    uav.push_back(*step.uav);
    std::vector<Obstacle> now = step.scenario->obstacles;
    obstacles.push_back(now);
  }
  std::vector<double> t;
  std::vector<UavState> uav;
  std::vector<std::vector<Obstacle>> obstacles;
};

Config Benchmark() {
  Config c;
  c.scenario.family = EncounterFamily::kScripted;
  c.scenario.object_motion = ObjectMotion::kConstantVelocity;
  c.sim.dt = 60.0;
  c.sim.time_limit = 2000.0;
  c.camera.rate_hz = 1.0 / 60.0;
  c.camera.noise_model = BearingNoiseModel::kConstant;
  c.process_noise.enabled = false;
  c.track.prerun_duration = 0.0;
  return c;
}

// Constant velocity: the object at step k is p0 + v k dt; the ownship
// flies its legs, its position the sum of the legs it has flown; the run
// ends at the script's duration, ok.
TEST(MovingWorld, ScriptedOwnshipAndConstantVelocityTruth) {
  const Config c = Benchmark();
  ASSERT_TRUE(c.Validate().ok()) << c.Validate().reason();
  TruthRecorder truth;
  const EpisodeResult r = RunEpisode(c, 1, 0, &truth);
  EXPECT_EQ(r.status, RunStatus::kOk) << r.reason;
  ASSERT_EQ(truth.t.size(), 33u);  // k = 0..32
  EXPECT_DOUBLE_EQ(r.final_time, 1920.0);
  const ScriptedObject& o = c.scenario.scripted.objects[0];
  Eigen::Vector3d own = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < truth.t.size(); ++k) {
    const double t = 60.0 * static_cast<double>(k);
    const Eigen::Vector3d expected = o.Position() + o.Velocity() * t;
    EXPECT_LT((truth.obstacles[k][0].position - expected).norm(), 1e-9)
        << "k " << k;
    EXPECT_LT((truth.uav[k].position - own).norm(), 1e-9) << "k " << k;
    EXPECT_EQ(truth.uav[k].velocity, c.scenario.scripted.OwnshipVelocity(t));
    own += c.scenario.scripted.OwnshipVelocity(t) * 60.0;
  }
}

// Nearly constant velocity: the truth wanders, the same for the same key
// and another for another run.
TEST(MovingWorld, NearlyConstantVelocityTruthIsKeyed) {
  Config c = Benchmark();
  c.scenario.object_motion = ObjectMotion::kNearlyConstantVelocity;
  c.scenario.object_motion_q = 9e-6;
  TruthRecorder a, b, other;
  RunEpisode(c, 1, 0, &a);
  RunEpisode(c, 1, 0, &b);
  RunEpisode(c, 1, 1, &other);
  const Eigen::Vector3d end = a.obstacles.back()[0].position;
  EXPECT_EQ(end, b.obstacles.back()[0].position);
  EXPECT_NE(end, other.obstacles.back()[0].position);
  const ScriptedObject& o = c.scenario.scripted.objects[0];
  const Eigen::Vector3d straight = o.Position() + o.Velocity() * 1920.0;
  // The position's std after 32 steps of 60 s: sqrt(q T^3 / 3) = 46 m per
  // axis; the wander is real and of that size.
  EXPECT_GT((end - straight).norm(), 1.0);
  EXPECT_LT((end - straight).norm(), 400.0);
}

// The closest approach to a moving intruder: the minimum over every step
// of the relative motion, checked against a fine sampling of the steps.
TEST(MovingWorld, ClosestApproachOfAMovingObstacleIsTheRelativeMotions) {
  Config c;
  c.scenario.family = EncounterFamily::kIntruder;
  c.scenario.object_motion = ObjectMotion::kConstantVelocity;
  c.sim.belief = BeliefSource::kTruth;
  ASSERT_TRUE(c.Validate().ok()) << c.Validate().reason();
  for (int run = 0; run < 10; ++run) {
    TruthRecorder truth;
    const EpisodeResult r = RunEpisode(c, 3, run, &truth);
    ASSERT_EQ(r.status, RunStatus::kOk) << r.reason;
    double sampled = 1e300;
    for (std::size_t k = 0; k + 1 < truth.t.size(); ++k) {
      for (int i = 0; i <= 64; ++i) {
        const double s = i / 64.0;
        const Eigen::Vector3d uav =
            (1 - s) * truth.uav[k].position + s * truth.uav[k + 1].position;
        const Eigen::Vector3d ob = (1 - s) * truth.obstacles[k][0].position +
                                   s * truth.obstacles[k + 1][0].position;
        sampled = std::min(sampled, (ob - uav).norm());
      }
    }
    const double reported = r.obstacles[0].closest_approach;
    EXPECT_LE(reported, sampled + 1e-9) << "run " << run;
    // A 64th of a step of relative motion (< 35 m/s x 0.02 s) at most.
    EXPECT_GE(reported, sampled - 0.02) << "run " << run;
  }
}

// Constant velocity at zero speed is the still world: the paper's runs
// bit for bit (the moving obstacle's closest approach reduces to the
// still one's).
TEST(MovingWorld, ZeroVelocityIsTheStillWorldBitForBit) {
  Config still;
  Config cv = still;
  cv.scenario.object_motion = ObjectMotion::kConstantVelocity;
  for (int obstacles : {1, 2}) {
    still.scenario.obstacles = obstacles;
    cv.scenario.obstacles = obstacles;
    for (int run = 0; run < 6; ++run) {
      const EpisodeResult a = RunEpisode(still, 9, run);
      const EpisodeResult b = RunEpisode(cv, 9, run);
      const RunsCsvLayout layout{obstacles, false};
      EXPECT_EQ(RunsCsvRow(a, layout), RunsCsvRow(b, layout))
          << obstacles << " obstacles, run " << run;
    }
  }
}

}  // namespace
}  // namespace avoidlab
