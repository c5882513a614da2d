#include "sim/episode.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>

#include "plant/random_streams.h"
#include "record/success_bands.h"
#include "sim/encounter_outcome.h"
#include "sim/simulated_camera.h"
#include "sim/track_bank.h"

namespace avoidlab {
namespace {

// What guidance steers on at this step: the smoothed track estimates, or
// the truth (sim.belief = truth, truth_with_tracks). Returns the number of
// obstacle beliefs filled in and sets `destination`; false when guidance
// has nothing to steer on yet (the destination is not tracked).
bool GuidanceBeliefs(const Scenario& scenario, const TrackBank& bank,
                     BeliefSource source, std::vector<ObstacleBelief>& beliefs,
                     int& count, Eigen::Vector3d& destination) {
  const bool truth = source != BeliefSource::kEstimated;
  count = 0;
  for (int i = 0; i < static_cast<int>(scenario.obstacles.size()); ++i) {
    if (!truth && !bank.track(i).initialized()) continue;
    ObstacleBelief& b = beliefs[static_cast<std::size_t>(count++)];
    b.position =
        truth ? scenario.obstacles[i].position : bank.track(i).Smoothed();
    b.safety_radius = scenario.obstacles[i].safety_radius;
  }
  const int d = scenario.destination_index();
  destination = truth ? scenario.destination : bank.track(d).Smoothed();
  return truth || bank.track(d).initialized();
}

}  // namespace

EpisodeResult RunEpisode(const Config& config, std::uint64_t seed,
                         std::uint64_t run, EpisodeObserver* observer) {
  const RandomStreams streams(seed, run);
  const Scenario scenario = DrawScenario(config.scenario, streams);
  const SimulatedCamera camera(scenario, config.camera, streams,
                               config.CameraPeriodSteps());
  const double dt = config.sim.dt;
  const long long prerun_steps =
      std::llround(config.track.prerun_duration / dt);
  const long long max_steps = std::llround(config.sim.time_limit / dt);
  const Eigen::Vector3d process_sigma = config.process_noise.StepSigma(dt);
  const int objects = scenario.object_count();
  const int obstacles = scenario.destination_index();

  TrackBank bank(config, scenario.range_guesses, ObjectNames(scenario), run);
  // With the truth belief source guidance is tested alone: no tracks run.
  if (config.sim.belief == BeliefSource::kTruth) bank.Stop();
  Guidance guidance(config.guidance);
  guidance.Reset(obstacles);
  std::vector<ObstacleBelief> beliefs(obstacles);
  std::vector<std::optional<Sighting>> sightings(objects);

  EpisodeResult result;
  result.run = run;
  UavState uav = scenario.uav;
  StartOutcome(scenario, uav, result);
  if (observer) observer->OnStart(scenario);
  for (int j = 0; j < objects; ++j) {
    if (!scenario.ObjectPosition(j).allFinite() || !uav.position.allFinite() ||
        !uav.velocity.allFinite()) {
      MarkFailed(result,
                 Status::Error(FailureCode::kNonFinite,
                               "the drawn scenario is not finite (extreme "
                               "scenario ranges)"));
      result.final_time = 0.0;
      if (observer) observer->OnEnd(result);
      return result;
    }
  }

  // With metrics on, the estimators' share of the run is timed (timing.csv).
  using Clock = std::chrono::steady_clock;
  const bool timed = config.metrics.enabled;
  bool destination_reached = false;
  long long k = 0;
  for (;; ++k) {
    const double t = k * dt;
    // Arrival: estimation and guidance are over; coast until passing.
    if (!destination_reached && (scenario.destination - uav.position).norm() <
                                    config.sim.arrival_radius) {
      destination_reached = true;
      bank.Stop();
      result.arrival_time = t;
    }
    // Measurements at this grid time, then the tracks' step (Steps 4-7.2).
    const bool measured = !bank.stopped() && camera.Measure(k, uav, sightings);
    const bool tracking = !bank.stopped();
    const auto step_start = timed ? Clock::now() : Clock::time_point{};
    const Status stepped =
        bank.Step(k, uav,
                  measured ? std::span<const std::optional<Sighting>>(sightings)
                           : std::span<const std::optional<Sighting>>());
    if (timed && tracking) {
      result.estimator_seconds +=
          std::chrono::duration<double>(Clock::now() - step_start).count();
      for (int j = 0; j < objects; ++j) {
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

    // Guidance (Step 7.3-7.6) after the pre-run; straight flight before.
    const bool closed_loop = k >= prerun_steps;
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    GuidanceDecision decision;
    Eigen::Vector3d destination_belief = scenario.destination;
    if (closed_loop && !destination_reached) {
      int count = 0;
      if (GuidanceBeliefs(scenario, bank, config.sim.belief, beliefs, count,
                          destination_belief)) {
        decision = guidance.Step(
            uav, std::span<const ObstacleBelief>(beliefs.data(), count),
            destination_belief);
        acceleration = LimitAcceleration(decision.acceleration,
                                         config.uav.acceleration_limit);
        if (decision.saturated) ++result.saturated_steps;
      }
    }
    if (observer) {
      EpisodeStep step;
      step.t = t;
      step.closed_loop = closed_loop;
      step.scenario = &scenario;
      step.uav = &uav;
      step.acceleration = acceleration;
      step.tracks = &bank.tracks();
      step.updated = bank.updated_flags();
      step.frozen = bank.frozen_flags();
      if (measured) step.sightings = sightings;
      step.tracking = tracking;
      step.obstacle_beliefs = &beliefs;
      step.destination_belief = destination_belief;
      step.decision = closed_loop && !destination_reached ? &decision : nullptr;
      observer->OnStep(step);
    }

    // Termination: the destination is passed (closing speed <= 0).
    if (closed_loop &&
        (scenario.destination - uav.position).dot(uav.velocity) <= 0.0) {
      break;
    }
    if (k >= max_steps) {
      result.status = RunStatus::kTimeout;
      result.reason = fmt::format("destination not passed after {}s",
                                  config.sim.time_limit);
      break;
    }

    // Plant (Step 7.7) with the truth process noise on the position.
    UavState next = PropagateUav(uav, acceleration, dt);
    next.position += process_sigma.cwiseProduct(
        streams.Normal3(Stream::kProcessNoise, 0, k));
    // Extreme but legal speeds or gains can overflow the kinematics.
    if (!next.position.allFinite() || !next.velocity.allFinite()) {
      MarkFailed(
          result,
          Status::Error(FailureCode::kNonFinite,
                        fmt::format("UAV state not finite at t={:.2f}s (speed "
                                    "or acceleration overflow)",
                                    t)));
      break;
    }
    RecordMove(scenario, bank, uav, next.position, t, result);

    // Time update of every track over [t, t + dt] (Steps 4.1-4.2).
    const auto predict_start = timed ? Clock::now() : Clock::time_point{};
    const Status predicted = bank.Predict(k, UavMotion{uav, acceleration, dt});
    if (timed && !bank.stopped()) {
      result.estimator_seconds +=
          std::chrono::duration<double>(Clock::now() - predict_start).count();
    }
    if (!predicted.ok()) {
      MarkFailed(result, predicted);
      break;
    }
    uav = next;
  }
  FinishRun(k, dt, bank, observer, result);
  return result;
}

}  // namespace avoidlab
