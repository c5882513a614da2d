#include "avoidlab/episode/encounter_outcome.h"

#include <algorithm>
#include <cmath>

#include "avoidlab/episode/geometry.h"

namespace avoidlab {

void StartOutcome(const Scenario& scenario, const UavState& uav,
                  EpisodeResult& result) {
  const int obstacles = scenario.destination_index();
  result.obstacles.resize(static_cast<std::size_t>(obstacles));
  result.tracks.assign(static_cast<std::size_t>(scenario.object_count()),
                       TrackOutcome{});
  for (int i = 0; i < obstacles; ++i) {
    result.obstacles[i].safety_radius = scenario.obstacles[i].safety_radius;
    result.obstacles[i].closest_approach =
        (scenario.obstacles[i].position - uav.position).norm();
    // No estimate there until a track has one (sim.belief = truth: never).
    result.obstacles[i].estimate_error_at_closest = std::nan("");
    result.obstacles[i].range_error_at_closest = std::nan("");
  }
  result.destination_miss = (scenario.destination - uav.position).norm();
}

void RecordPrerunRangeErrors(const Scenario& scenario, const TrackBank& bank,
                             const UavState& uav, EpisodeResult& result) {
  for (int j = 0; j < scenario.object_count(); ++j) {
    if (!bank.finished_prerun(j)) continue;
    const double truth = (scenario.ObjectPosition(j) - uav.position).norm();
    result.tracks[static_cast<std::size_t>(j)].prerun_range_error =
        ((bank.track(j).Current(uav) - uav.position).norm() - truth) / truth;
  }
}

void RecordMove(const Scenario& scenario,
                std::span<const Eigen::Vector3d> obstacles_before,
                const TrackBank& bank, const UavState& from,
                const Eigen::Vector3d& to, double t, EpisodeResult& result) {
  const bool moved = !obstacles_before.empty();
  for (int i = 0; i < scenario.destination_index(); ++i) {
    ObstacleOutcome& o = result.obstacles[i];
    const Eigen::Vector3d& now = scenario.obstacles[i].position;
    // At time t, the object at `truth`; over the step the relative motion
    // is the UAV's minus the object's.
    const Eigen::Vector3d& truth = moved ? obstacles_before[i] : now;
    const double d =
        moved ? SegmentDistance(truth, from.position, to - (now - truth))
              : SegmentDistance(truth, from.position, to);
    if (d < o.closest_approach) {
      o.closest_approach = d;
      o.time_of_closest_approach = t;
      if (bank.track(i).initialized()) {
        const Eigen::Vector3d estimate = bank.track(i).Smoothed();
        o.estimate_error_at_closest = (estimate - truth).norm();
        o.range_error_at_closest =
            (estimate - from.position).norm() - (truth - from.position).norm();
      }
    }
  }
  result.destination_miss =
      std::min(result.destination_miss,
               SegmentDistance(scenario.destination, from.position, to));
}

void MarkFailed(EpisodeResult& result, const Status& status) {
  result.status = RunStatus::kFailed;
  result.reason = status.reason();
  result.failure_code = status.code();
}

void FinishRun(long long k, double dt, const TrackBank& bank,
               EpisodeObserver* observer, EpisodeResult& result) {
  result.steps = k;
  result.final_time = k * dt;
  result.track_failures = bank.failures();
  result.track_failure_reason = bank.first_failure_reason();
  if (observer) observer->OnEnd(result);
}

}  // namespace avoidlab
