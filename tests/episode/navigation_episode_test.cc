// The navigation error in an episode: the estimators and their guidance
// fly on the believed state, the perfect-information reference on the
// truth, untouched.

#include <gtest/gtest.h>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode.h"

namespace avoidlab {
namespace {

TEST(NavigationEpisode, EstimatesSeeTheErrorThePerfectReferenceDoesNot) {
  Config config;
  config.navigation.position_sigma = 2.0;
  config.navigation.attitude_sigma_deg = 0.5;
  config.navigation.correlation_time_s = 5.0;
  ASSERT_TRUE(config.Validate().ok()) << config.Validate().reason();
  Config exact;
  const EpisodeResult with = RunEpisode(config, 1, 2);
  const EpisodeResult without = RunEpisode(exact, 1, 2);
  EXPECT_NE(with.obstacles[0].closest_approach,
            without.obstacles[0].closest_approach);
  config.sim.belief = BeliefSource::kTruth;
  exact.sim.belief = BeliefSource::kTruth;
  const EpisodeResult truth_with = RunEpisode(config, 1, 2);
  const EpisodeResult truth_without = RunEpisode(exact, 1, 2);
  EXPECT_EQ(truth_with.obstacles[0].closest_approach,
            truth_without.obstacles[0].closest_approach);
  EXPECT_EQ(truth_with.final_time, truth_without.final_time);
}

}  // namespace
}  // namespace avoidlab
