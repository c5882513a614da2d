#include "avoidlab/episode/flight.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <optional>
#include <vector>

#include "avoidlab/episode/encounter_outcome.h"

namespace avoidlab {

void FlySteps(const Config& config, Scenario& world, long long first_step,
              UavState uav, const MeasurementSource& source, Pilot& pilot,
              TrackBank& bank, EpisodeObserver* observer, EpisodeResult& result,
              MovingObjects* motion, NavigationError* navigation,
              Associator* associator) {
  const Scenario& scenario = world;
  const double dt = config.sim.dt;
  const long long prerun_steps =
      std::llround(config.track.prerun_duration / dt);
  const int objects = scenario.object_count();
  // The source's slots (the objects', then any false alarms), and with
  // data association the bank's slots' detections.
  std::vector<std::optional<Sighting>> sightings(static_cast<std::size_t>(
      objects + Camera(config.camera).ClutterCapacity()));
  std::vector<std::optional<Sighting>> assigned(
      associator ? static_cast<std::size_t>(bank.size()) : 0);
  // With metrics on, the estimators' share of the run is timed (timing.csv).
  using Clock = std::chrono::steady_clock;
  const bool timed = config.metrics.enabled;
  auto seconds_since = [](Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  FlightTally tally = StartTally(config.scenario, dt, uav,
                                 static_cast<double>(first_step) * dt);
  long long k = first_step;
  for (;; ++k) {
    const double t = static_cast<double>(k) * dt;
    pilot.BeginStep(k, t, uav, bank, result);
    // What the avionics believe of the UAV: the truth, or the truth with
    // the navigation error of this step.
    if (navigation) navigation->Advance(k);
    const UavState believed = navigation ? navigation->Believed(uav) : uav;
    // Measurements at this grid time, then the tracks' step (Steps 4-7.2).
    const bool tracking = !bank.stopped();
    const bool measured = tracking && source.Measure(k, uav, sightings);
    const auto step_start = timed ? Clock::now() : Clock::time_point{};
    if (measured && associator) {
      associator->Assign(k, t, believed, bank, sightings, assigned);
    }
    const Status stepped =
        bank.Step(k, believed,
                  measured ? std::span<const std::optional<Sighting>>(
                                 associator ? assigned : sightings)
                           : std::span<const std::optional<Sighting>>());
    if (measured && associator && stepped.ok()) {
      associator->Score(scenario, bank, believed);
    }
    if (tracking) {
      if (timed) result.estimator_seconds += seconds_since(step_start);
      for (int j = 0; j < bank.size(); ++j) {
        result.track_steps += bank.track(j).initialized() && !bank.frozen(j);
      }
    }
    // Before a failure check: a later object failing at the pre-run's
    // end leaves the earlier ones' re-initialisation errors recorded.
    RecordPrerunRangeErrors(scenario, bank, uav, result);
    if (!stepped.ok()) {
      MarkFailed(result, stepped);
      break;
    }

    const bool closed_loop = k >= prerun_steps;
    EpisodeStep step;
    const Eigen::Vector3d acceleration =
        pilot.Command(k, closed_loop, uav, believed, bank, step, result);
    if (observer) {
      step.t = t;
      step.closed_loop = closed_loop;
      step.scenario = &scenario;
      step.uav = &uav;
      step.acceleration = acceleration;
      step.tracks = &bank.tracks();
      step.updated = bank.updated_flags();
      step.frozen = bank.frozen_flags();
      if (measured) {
        step.sightings = std::span<const std::optional<Sighting>>(
            sightings.data(), static_cast<std::size_t>(objects));
      }
      if (associator) step.object_of_slot = bank.objects_of_slots();
      step.tracking = tracking;
      observer->OnStep(step);
    }
    if (pilot.Done(k, closed_loop, uav, result)) break;

    const UavState next = pilot.Next(k, uav, acceleration);
    if (!next.position.allFinite() || !next.velocity.allFinite()) {
      MarkFailed(result,
                 Status::Error(FailureCode::kNonFinite,
                               fmt::format("UAV state not finite at t={:.2f}s "
                                           "({})",
                                           t, pilot.OverflowCause())));
      break;
    }
    const bool moved = motion && motion->moves();
    if (moved) motion->Advance(k, world);
    RecordMove(scenario,
               moved ? std::span<const Eigen::Vector3d>(motion->before())
                     : std::span<const Eigen::Vector3d>(),
               bank, uav, next.position, t, tally, result);
    // Time update of every track over [t, t + dt] (Steps 4.1-4.2).
    const auto predict_start = timed ? Clock::now() : Clock::time_point{};
    const Status predicted =
        bank.Predict(k, UavMotion{believed, acceleration, dt});
    if (timed && !bank.stopped()) {
      result.estimator_seconds += seconds_since(predict_start);
    }
    if (!predicted.ok()) {
      MarkFailed(result, predicted);
      break;
    }
    uav = next;
  }
  FinishRun(k, dt, bank, observer, result);
}

}  // namespace avoidlab
