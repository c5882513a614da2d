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

// What the outcome carries from step to step: the NMAC volume, the step,
// and the path flown since the start (for the cost of avoiding).
struct FlightTally {
  NmacVolume nmac = NmacVolume::kSafetySphere;
  double nmac_horizontal = 0.0, nmac_vertical = 0.0;  // [m]
  double dt = 0.0;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  double start_time = 0.0;
  double start_speed = 0.0;
  double path = 0.0;  // flown so far, the integral of the speed [m]
};

// Before the first step: the outcome with the UAV at `uav`.
void StartOutcome(const Scenario& scenario, const UavState& uav,
                  EpisodeResult& result);

// The tally of a flight that starts at `uav` at time `t`.
FlightTally StartTally(const ScenarioOptions& options, double dt,
                       const UavState& uav, double t);

// After a track bank step at UAV state `uav`: the relative range error of
// every track whose pre-run has just ended.
void RecordPrerunRangeErrors(const Scenario& scenario, const TrackBank& bank,
                             const UavState& uav, EpisodeResult& result);

// The UAV's move from `from` to `to` over the step that starts at time `t`,
// the obstacles now at `scenario`'s positions; `obstacles_before` holds
// their positions at t when they moved over the step (empty: they stand
// still). The closest approach, the horizontal separation and the NMAC
// test of a moving obstacle are those of the relative motion, both moving
// linearly over the step (episode/geometry.h).
void RecordMove(const Scenario& scenario,
                std::span<const Eigen::Vector3d> obstacles_before,
                const TrackBank& bank, const UavState& from,
                const Eigen::Vector3d& to, double t, FlightTally& tally,
                EpisodeResult& result);

// The run failed with `status` (its reason and failure code).
void MarkFailed(EpisodeResult& result, const Status& status);

// After the last step k: the step count, the final time, the track bank's
// failure count and first reason; then the observer's OnEnd.
void FinishRun(long long k, double dt, const TrackBank& bank,
               EpisodeObserver* observer, EpisodeResult& result);

}  // namespace avoidlab
