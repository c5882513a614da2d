#pragma once

// The encounter's outcome as the UAV moves past the objects: the closest
// approach to each obstacle (and the estimate error there), the miss of
// the destination and the range error after the pre-run. Shared by the
// closed-loop episode and the replay of a log; with an unknown truth
// (NaN positions) every distance stays NaN.

#include <Eigen/Core>
#include <span>

#include "avoidlab/episode/episode_step.h"
#include "avoidlab/episode/track_bank.h"
#include "avoidlab/plant/scenario.h"

namespace avoidlab {

// Before the first step: the outcome with the UAV at `uav`.
void StartOutcome(const Scenario& scenario, const UavState& uav,
                  EpisodeResult& result);

// After a track bank step at UAV state `uav`: the relative range error of
// every track whose pre-run has just ended.
void RecordPrerunRangeErrors(const Scenario& scenario, const TrackBank& bank,
                             const UavState& uav, EpisodeResult& result);

// The UAV's move from `from` to `to` over the step that starts at time `t`,
// the obstacles now at `scenario`'s positions; `obstacles_before` holds
// their positions at t when they moved over the step (empty: they stand
// still). The closest approach of a moving obstacle is that of the
// relative motion, both moving linearly over the step.
void RecordMove(const Scenario& scenario,
                std::span<const Eigen::Vector3d> obstacles_before,
                const TrackBank& bank, const UavState& from,
                const Eigen::Vector3d& to, double t, EpisodeResult& result);

// The run failed with `status` (its reason and failure code).
void MarkFailed(EpisodeResult& result, const Status& status);

// After the last step k: the step count, the final time, the track bank's
// failure count and first reason; then the observer's OnEnd.
void FinishRun(long long k, double dt, const TrackBank& bank,
               EpisodeObserver* observer, EpisodeResult& result);

}  // namespace avoidlab
