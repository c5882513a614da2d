// Guidance alone in the closed loop: the `truth` belief source feeds the
// true obstacle and destination positions, so with the default gains the
// UAV must skim every safety sphere and reach the destination.

#include <gtest/gtest.h>

#include <tuple>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/record/success_bands.h"

namespace avoidlab {
namespace {

class TruthClosedLoop
    : public ::testing::TestWithParam<std::tuple<int, GuidanceLawKind>> {};

TEST_P(TruthClosedLoop, SkimsTheSafetySphereAndReachesTheDestination) {
  Config config;
  config.sim.belief = BeliefSource::kTruth;
  config.scenario.obstacles = std::get<0>(GetParam());
  config.guidance.law = std::get<1>(GetParam());
  ASSERT_TRUE(config.Validate().ok());
  constexpr int kRuns = 150;
  int in_s1 = 0;
  double worst_ratio = 1e9, worst_miss = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    const EpisodeResult r = RunEpisode(config, 2024, run);
    ASSERT_EQ(r.status, RunStatus::kOk) << "run " << run << ": " << r.reason;
    bool all_s1 = true;
    for (const ObstacleOutcome& o : r.obstacles) {
      const double ratio = o.closest_approach / o.safety_radius;
      worst_ratio = std::min(worst_ratio, ratio);
      EXPECT_GE(ratio, 0.97) << "run " << run;
      all_s1 = all_s1 && ratio >= 0.9 && ratio <= 1.1;
    }
    EXPECT_LT(r.destination_miss, kDestinationMissLimit) << "run " << run;
    worst_miss = std::max(worst_miss, r.destination_miss);
    in_s1 += all_s1 && r.destination_miss < kDestinationMissLimit;
  }
  // >= 95 % inside S-1 (every obstacle at once).
  EXPECT_GE(in_s1, 0.95 * kRuns)
      << "worst D/d " << worst_ratio << ", worst miss " << worst_miss;
  RecordProperty("s1_runs", in_s1);
}

INSTANTIATE_TEST_SUITE_P(
    BothLawsBothScenarios, TruthClosedLoop,
    ::testing::Combine(::testing::Values(1, 2),
                       ::testing::Values(GuidanceLawKind::kDgg,
                                         GuidanceLawKind::kNgg)),
    [](const auto& info) {
      return std::to_string(std::get<0>(info.param)) + "obstacles_" +
             std::string(
                 kGuidanceLawNames[static_cast<int>(std::get<1>(info.param))]);
    });

}  // namespace
}  // namespace avoidlab
