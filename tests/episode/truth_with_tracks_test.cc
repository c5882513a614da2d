// sim.belief = truth_with_tracks: guidance flies on the truth while every
// track still runs, so estimators are compared open loop on an identical
// trajectory.

#include <gtest/gtest.h>

#include <vector>

#include "avoidlab/episode/episode.h"

namespace avoidlab {
namespace {

struct PathRecorder final : EpisodeObserver {
  std::vector<Eigen::Vector3d> path;
  int steps_with_tracks = 0;
  void OnStep(const EpisodeStep& step) override {
    path.push_back(step.uav->position);
    for (const Track& t : *step.tracks) {
      if (t.initialized()) {
        ++steps_with_tracks;
        break;
      }
    }
  }
};

PathRecorder Fly(BeliefSource belief, const std::string& kind,
                 std::uint64_t run) {
  Config config;
  config.sim.belief = belief;
  config.sim.on_track_failure = TrackFailurePolicy::kFreezeTrack;
  config.estimator.obstacles = kind;
  config.estimator.destination = kind;
  PathRecorder recorder;
  RunEpisode(config, 11, run, &recorder);
  return recorder;
}

TEST(TruthWithTracks, SameTrajectoryWhateverTheEstimator) {
  for (std::uint64_t run : {0u, 3u, 5u}) {
    const PathRecorder truth = Fly(BeliefSource::kTruth, "spherical_ekf", run);
    const PathRecorder spherical =
        Fly(BeliefSource::kTruthWithTracks, "spherical_ekf", run);
    const PathRecorder cartesian =
        Fly(BeliefSource::kTruthWithTracks, "cartesian_ekf", run);
    ASSERT_GT(truth.path.size(), 1000u);
    ASSERT_EQ(spherical.path.size(), truth.path.size()) << "run " << run;
    ASSERT_EQ(cartesian.path.size(), truth.path.size()) << "run " << run;
    for (std::size_t k = 0; k < truth.path.size(); ++k) {
      // Bit-identical: the tracks must not touch the flight.
      ASSERT_EQ(spherical.path[k], truth.path[k])
          << "run " << run << " k " << k;
      ASSERT_EQ(cartesian.path[k], truth.path[k])
          << "run " << run << " k " << k;
    }
    // The tracks did run (they do not under belief = truth).
    EXPECT_EQ(truth.steps_with_tracks, 0);
    EXPECT_GT(spherical.steps_with_tracks, 1000);
    EXPECT_GT(cartesian.steps_with_tracks, 1000);
  }
}

TEST(TruthWithTracks, ClosedLoopTrajectoriesDifferByEstimator) {
  // The contrast that makes the test above meaningful.
  const PathRecorder spherical =
      Fly(BeliefSource::kEstimated, "spherical_ekf", 3);
  const PathRecorder cartesian =
      Fly(BeliefSource::kEstimated, "cartesian_ekf", 3);
  const std::size_t n = std::min(spherical.path.size(), cartesian.path.size());
  bool differ = spherical.path.size() != cartesian.path.size();
  for (std::size_t k = 0; k < n && !differ; ++k) {
    differ = spherical.path[k] != cartesian.path[k];
  }
  EXPECT_TRUE(differ);
}

}  // namespace
}  // namespace avoidlab
