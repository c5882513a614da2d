#pragma once

#include <array>
#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// What guidance is fed: the smoothed estimates of the tracks (closed loop);
// the true positions with no tracks (guidance alone); or the true positions
// while every track still runs on the same bearings (open-loop estimator
// comparison on an identical trajectory).
enum class BeliefSource { kEstimated = 0, kTruth = 1, kTruthWithTracks = 2 };
inline constexpr std::array<std::string_view, 3> kBeliefSourceNames = {
    "estimated", "truth", "truth_with_tracks"};

// What a numerical failure of one track does to its run.
enum class TrackFailurePolicy { kFailRun = 0, kFreezeTrack = 1 };
inline constexpr std::array<std::string_view, 2> kTrackFailurePolicyNames = {
    "fail_run", "freeze_track"};

struct SimOptions {
  double dt = 0.02;           // s, simulation and guidance step
  double time_limit = 300.0;  // s, a run still flying then is a timeout
  // Inside this true distance of the destination the mission has arrived:
  // estimation and guidance stop and the UAV coasts on until it passes the
  // destination, so the miss distance is still measured exactly.
  double arrival_radius = 10.0;  // m (Table 1 miss limit)
  BeliefSource belief = BeliefSource::kEstimated;
  TrackFailurePolicy on_track_failure = TrackFailurePolicy::kFailRun;

  void DescribeFields(FieldVisitor& v);
};

struct MonteCarloOptions {
  long long runs = 1000;
  long long seed = 1;
  int threads = 0;  // 0 = all cores

  void DescribeFields(FieldVisitor& v);
};

}  // namespace avoidlab
