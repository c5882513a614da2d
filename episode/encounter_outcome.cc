#include "avoidlab/episode/encounter_outcome.h"

#include <algorithm>
#include <cmath>

#include "avoidlab/common/not_a_number.h"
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
    const Eigen::Vector3d r = scenario.obstacles[i].position - uav.position;
    result.obstacles[i].min_horizontal_separation = r.head<2>().norm();
    // Inside the volume at the start counts too (NaN for an unknown truth).
    result.obstacles[i].nmac = r.allFinite() ? 0.0 : std::nan("");
  }
  result.destination_miss = (scenario.destination - uav.position).norm();
}

FlightTally StartTally(const ScenarioOptions& options, double dt,
                       const UavState& uav, double t) {
  FlightTally tally;
  tally.nmac = options.nmac;
  tally.nmac_horizontal = options.nmac_horizontal;
  tally.nmac_vertical = options.nmac_vertical;
  tally.dt = dt;
  tally.start = uav.position;
  tally.start_time = t;
  tally.start_speed = uav.velocity.norm();
  return tally;
}

void RecordPrerunRangeErrors(const Scenario& scenario, const TrackBank& bank,
                             const UavState& uav, EpisodeResult& result) {
  // Slot j follows object bank.object_of(j) (itself without data
  // association; none for a false alarm's track).
  for (int j = 0; j < bank.size(); ++j) {
    const int object = bank.object_of(j);
    if (!bank.finished_prerun(j) || object < 0) continue;
    const double truth =
        (scenario.ObjectPosition(object) - uav.position).norm();
    result.tracks[static_cast<std::size_t>(object)].prerun_range_error =
        ((bank.track(j).Current(uav) - uav.position).norm() - truth) / truth;
  }
}

void RecordMove(const Scenario& scenario,
                std::span<const Eigen::Vector3d> obstacles_before,
                const TrackBank& bank, const UavState& from,
                const Eigen::Vector3d& to, double t, FlightTally& tally,
                EpisodeResult& result) {
  const bool moved = !obstacles_before.empty();
  for (int i = 0; i < scenario.destination_index(); ++i) {
    ObstacleOutcome& o = result.obstacles[i];
    const Eigen::Vector3d& now = scenario.obstacles[i].position;
    // At time t, the object at `truth`; over the step the relative motion
    // is the UAV's minus the object's: the object relative to the UAV runs
    // from `a` to `b`.
    const Eigen::Vector3d& truth = moved ? obstacles_before[i] : now;
    const Eigen::Vector3d a = truth - from.position;
    const Eigen::Vector3d b = now - to;
    const double d =
        moved ? SegmentDistance(truth, from.position, to - (now - truth))
              : SegmentDistance(truth, from.position, to);
    o.min_horizontal_separation =
        std::min(o.min_horizontal_separation, HorizontalSegmentDistance(a, b));
    const bool entered =
        tally.nmac == NmacVolume::kCylinder
            ? SegmentEntersCylinder(a, b, tally.nmac_horizontal,
                                    tally.nmac_vertical)
            : d < o.safety_radius;
    if (entered && o.nmac == 0.0) o.nmac = 1.0;
    if (d < o.closest_approach) {
      o.closest_approach = d;
      o.time_of_closest_approach = t;
      if (const int j = bank.slot_of(i);
          j >= 0 && bank.track(j).initialized()) {
        const Eigen::Vector3d estimate = bank.track(j).Smoothed();
        o.estimate_error_at_closest = (estimate - truth).norm();
        o.range_error_at_closest =
            (estimate - from.position).norm() - (truth - from.position).norm();
      }
    }
  }
  // The cost of avoiding, measured where the path comes closest to the
  // destination. The path flown is the integral of the UAV's speed: the
  // chords between the noisy positions would add the process noise's
  // jitter to it (about 15 m over an AVOIDDS encounter).
  const double step_length = from.velocity.norm() * tally.dt;
  const double s =
      SegmentClosestParameter(scenario.destination, from.position, to);
  const Eigen::Vector3d closest = from.position + s * (to - from.position);
  const double miss = (closest - scenario.destination).norm();
  if (miss < result.destination_miss) {
    result.destination_miss = miss;
    const double straight = (closest - tally.start).norm();
    result.extra_path = tally.path + s * step_length - straight;
    result.extra_time =
        tally.start_speed > 0.0
            ? t + s * tally.dt - tally.start_time - straight / tally.start_speed
            : kNaN;
  }
  tally.path += step_length;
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
