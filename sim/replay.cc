#include "sim/replay.h"

#include <fmt/format.h>

#include <cmath>

#include "sim/encounter_outcome.h"
#include "sim/logged_measurements.h"
#include "sim/metrics/track_metrics_recorder.h"
#include "sim/track_bank.h"

namespace avoidlab {
namespace {

// The acceleration over the interval that starts at log step i: the logged
// one, or else the velocity change to the next logged step over its time
// (zero after the last step).
Eigen::Vector3d StepAcceleration(const BearingLog& log, std::size_t i,
                                 double dt) {
  const LoggedStep& step = log.steps[i];
  if (step.acceleration) return *step.acceleration;
  if (i + 1 >= log.steps.size()) return Eigen::Vector3d::Zero();
  const LoggedStep& next = log.steps[i + 1];
  return (next.uav.velocity - step.uav.velocity) /
         (static_cast<double>(next.k - step.k) * dt);
}

}  // namespace

Scenario ReplayScenario(const Config& config, const BearingLog& log) {
  const Eigen::Vector3d unknown =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Scenario scenario;
  scenario.uav = log.steps.front().uav;
  for (int i = 0; i < log.obstacles; ++i) {
    const auto& truth = log.truth[static_cast<std::size_t>(i)];
    scenario.obstacles.push_back(
        {truth ? *truth : unknown, config.scenario.safety_radius});
  }
  const auto& destination = log.truth.back();
  scenario.destination = destination ? *destination : unknown;
  scenario.range_guesses = log.range_guesses;
  return scenario;
}

EpisodeResult ReplayLog(const Config& config, const BearingLog& log,
                        EpisodeObserver* observer) {
  const Scenario scenario = ReplayScenario(config, log);
  const LoggedMeasurements source(log);
  const double dt = config.sim.dt;
  const long long prerun_steps =
      std::llround(config.track.prerun_duration / dt);
  const int objects = scenario.object_count();
  TrackBank bank(config, scenario.range_guesses, ObjectNames(scenario));
  std::vector<std::optional<Sighting>> sightings(objects);
  const std::vector<ObstacleBelief> no_beliefs;

  EpisodeResult result;
  UavState uav = scenario.uav;
  StartOutcome(scenario, uav, result);
  for (int i = 0; i < log.obstacles; ++i) {
    if (!log.truth[static_cast<std::size_t>(i)]) {
      result.obstacles[i].time_of_closest_approach = std::nan("");
    }
  }
  if (observer) observer->OnStart(scenario);

  const long long last_k = log.steps.back().k;
  std::size_t next_logged = 0;  // the first log step not yet reached
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  long long k = log.steps.front().k;
  for (;; ++k) {
    const double t = k * dt;
    // A logged step brings the UAV state and motion; between logged steps
    // the UAV flies on with the last one.
    if (next_logged < log.steps.size() && log.steps[next_logged].k == k) {
      uav = log.steps[next_logged].uav;
      acceleration = StepAcceleration(log, next_logged, dt);
      ++next_logged;
    }
    const bool measured = source.Measure(k, uav, sightings);
    const Status stepped =
        bank.Step(k, uav,
                  measured ? std::span<const std::optional<Sighting>>(sightings)
                           : std::span<const std::optional<Sighting>>());
    RecordPrerunRangeErrors(scenario, bank, uav, result);
    if (!stepped.ok()) {
      MarkFailed(result, stepped);
      break;
    }
    if (observer) {
      EpisodeStep step;
      step.t = t;
      step.closed_loop = k >= prerun_steps;
      step.scenario = &scenario;
      step.uav = &uav;
      step.acceleration = acceleration;
      step.tracks = &bank.tracks();
      step.updated = bank.updated_flags();
      step.frozen = bank.frozen_flags();
      if (measured) step.sightings = sightings;
      step.tracking = true;
      step.obstacle_beliefs = &no_beliefs;
      step.destination_belief = scenario.destination;
      observer->OnStep(step);
    }
    if (k == last_k) break;

    const bool next_is_logged = log.steps[next_logged].k == k + 1;
    const UavState next = next_is_logged ? log.steps[next_logged].uav
                                         : PropagateUav(uav, acceleration, dt);
    if (!next.position.allFinite() || !next.velocity.allFinite()) {
      MarkFailed(result,
                 Status::Error(FailureCode::kNonFinite,
                               fmt::format("UAV state not finite at t={:.2f}s "
                                           "(propagated over a gap)",
                                           t)));
      break;
    }
    RecordMove(scenario, bank, uav, next.position, t, result);
    const Status predicted = bank.Predict(k, UavMotion{uav, acceleration, dt});
    if (!predicted.ok()) {
      MarkFailed(result, predicted);
      break;
    }
    uav = next;
  }
  FinishRun(k, dt, bank, observer, result);
  return result;
}

void DropMetricsWithoutTruth(const BearingLog& log, EpisodeResult& result) {
  for (int j = 0; j < log.object_count(); ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (!log.truth[ju] && ju < result.tracks.size()) {
      result.tracks[ju].metrics = TrackMetrics{};
    }
  }
}

}  // namespace avoidlab
