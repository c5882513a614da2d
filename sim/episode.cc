#include "sim/episode.h"

#include <fmt/format.h>

#include <cmath>

#include "estimators/registry.h"
#include "plant/camera.h"
#include "plant/random_streams.h"
#include "sim/geometry.h"
#include "sim/success_bands.h"

namespace avoidlab {
namespace {

std::string ObjectName(const Scenario& s, int object) {
  return object == s.destination_index()
             ? std::string("destination")
             : fmt::format("obstacle {}", object + 1);
}

}  // namespace

bool BandSuccess(const EpisodeResult& result, int band, int obstacle) {
  if (result.status == RunStatus::kFailed) return false;
  auto one = [&](const ObstacleOutcome& o) {
    return InSuccessBand(band, o.closest_approach, o.safety_radius,
                         result.destination_miss);
  };
  if (obstacle >= 0) return one(result.obstacles[obstacle]);
  for (const ObstacleOutcome& o : result.obstacles) {
    if (!one(o)) return false;
  }
  return true;
}

EpisodeResult RunEpisode(const Config& config, std::uint64_t seed,
                         std::uint64_t run, EpisodeObserver* observer) {
  const RandomStreams streams(seed, run);
  const Scenario scenario = DrawScenario(config.scenario, streams);
  const Camera camera(config.camera);
  const int camera_period = config.CameraPeriodSteps();
  const double dt = config.sim.dt;
  const long long prerun_steps =
      std::llround(config.track.prerun_duration / dt);
  const long long max_steps = std::llround(config.sim.time_limit / dt);
  const Eigen::Vector3d process_sigma = config.process_noise.StepSigma(dt);
  const int objects = scenario.object_count();
  const int destination = scenario.destination_index();
  const int obstacles = destination;

  std::vector<Track> tracks;
  tracks.reserve(objects);
  for (int j = 0; j < objects; ++j) {
    const EstimatorKind kind = j == destination ? config.estimator.destination
                                                : config.estimator.obstacles;
    tracks.emplace_back(MakeEstimator(kind, config.estimator), config.track);
  }
  Guidance guidance(config.guidance);
  guidance.Reset(obstacles);
  std::vector<ObstacleBelief> beliefs(obstacles);

  EpisodeResult result;
  result.run = run;
  result.obstacles.resize(obstacles);
  result.prerun_range_error.assign(objects, std::nan(""));
  UavState uav = scenario.uav;
  for (int i = 0; i < obstacles; ++i) {
    result.obstacles[i].safety_radius = scenario.obstacles[i].safety_radius;
    result.obstacles[i].closest_approach =
        (scenario.obstacles[i].position - uav.position).norm();
  }
  result.destination_miss = (scenario.destination - uav.position).norm();

  // A failed track either fails the run (returns true: stop) or freezes.
  std::vector<char> frozen(objects, 0);
  auto fail = [&](long long k, int object, const Status& status) {
    std::string reason = fmt::format("{} at t={:.2f}s: {}",
                                     ObjectName(scenario, object), k * dt,
                                     status.reason());
    if (config.sim.on_track_failure == TrackFailurePolicy::kFailRun) {
      result.status = RunStatus::kFailed;
      result.reason = std::move(reason);
      return true;
    }
    frozen[object] = 1;
    if (result.track_failures++ == 0) {
      result.track_failure_reason = std::move(reason);
    }
    return false;
  };

  // With the truth belief source guidance is tested alone: no tracks run.
  const bool estimate = config.sim.belief == BeliefSource::kEstimated;
  bool tracking_stopped = !estimate;
  bool destination_reached = false;
  long long k = 0;
  for (;; ++k) {
    const double t = k * dt;
    // Arrival: estimation and guidance are over; coast until passing.
    if (!destination_reached && (scenario.destination - uav.position).norm() <
                                    config.sim.arrival_radius) {
      destination_reached = true;
      tracking_stopped = true;
      result.arrival_time = t;
    }
    // Measurements at this grid time (Step 4.5), then the update (4.6-4.7).
    if (!tracking_stopped && k % camera_period == 0) {
      for (int j = 0; j < objects; ++j) {
        const Eigen::Vector3d relative =
            scenario.ObjectPosition(j) - uav.position;
        // The noise draw is taken whether or not it is used (CRN).
        const Eigen::Vector2d noise =
            streams.Normal2(Stream::kMeasurementNoise, j, k);
        const auto bearing = camera.Measure(relative, noise);
        if (!bearing || frozen[j]) continue;
        Status s = tracks[j].initialized()
                       ? tracks[j].Update(uav, *bearing)
                       : tracks[j].Initialize(uav, *bearing,
                                              scenario.range_guesses[j],
                                              k < prerun_steps);
        if (!s.ok() && fail(k, j, s)) break;
      }
      if (result.status == RunStatus::kFailed) break;
    }
    // Pre-run bookkeeping (Steps 4-6) and the smoothing window (Step 7.2).
    for (int j = 0; j < objects && !tracking_stopped; ++j) {
      if (!tracks[j].initialized() || k == 0 || frozen[j]) continue;
      tracks[j].Record(uav);
      if (k == prerun_steps) {
        if (Status s = tracks[j].FinishPrerun(uav); !s.ok()) {
          if (fail(k, j, s)) break;
          continue;
        }
        const double truth = (scenario.ObjectPosition(j) - uav.position).norm();
        result.prerun_range_error[j] =
            ((tracks[j].Current(uav) - uav.position).norm() - truth) / truth;
        tracks[j].Record(uav);
      }
    }
    if (result.status == RunStatus::kFailed) break;

    // Guidance (Step 7.3-7.6) after the pre-run; straight flight before.
    const bool closed_loop = k >= prerun_steps;
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    GuidanceDecision decision;
    Eigen::Vector3d destination_belief = scenario.destination;
    int belief_count = 0;
    if (closed_loop && !destination_reached) {
      const bool truth = config.sim.belief == BeliefSource::kTruth;
      for (int i = 0; i < obstacles; ++i) {
        if (!truth && !tracks[i].initialized()) continue;
        beliefs[belief_count].position = truth
                                             ? scenario.obstacles[i].position
                                             : tracks[i].Smoothed();
        beliefs[belief_count].safety_radius =
            scenario.obstacles[i].safety_radius;
        ++belief_count;
      }
      if (!truth) destination_belief = tracks[destination].Smoothed();
      if (truth || tracks[destination].initialized()) {
        decision = guidance.Step(
            uav, std::span<const ObstacleBelief>(beliefs.data(), belief_count),
            destination_belief);
        acceleration =
            LimitAcceleration(decision.acceleration,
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
      step.tracks = &tracks;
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
    for (int i = 0; i < obstacles; ++i) {
      ObstacleOutcome& o = result.obstacles[i];
      const double d = SegmentDistance(scenario.obstacles[i].position,
                                       uav.position, next.position);
      if (d < o.closest_approach) {
        o.closest_approach = d;
        o.time_of_closest_approach = t;
        if (tracks[i].initialized()) {
          const Eigen::Vector3d estimate = tracks[i].Smoothed();
          const Eigen::Vector3d truth = scenario.obstacles[i].position;
          o.estimate_error_at_closest = (estimate - truth).norm();
          o.range_error_at_closest = (estimate - uav.position).norm() -
                                     (truth - uav.position).norm();
        }
      }
    }
    result.destination_miss =
        std::min(result.destination_miss,
                 SegmentDistance(scenario.destination, uav.position,
                                 next.position));

    // Time update of every track over [t, t + dt] (Steps 4.1-4.2).
    const UavMotion motion{uav, acceleration, dt};
    for (int j = 0; j < objects && !tracking_stopped; ++j) {
      if (!tracks[j].initialized() || frozen[j]) continue;
      if (Status s = tracks[j].Predict(motion); !s.ok() && fail(k, j, s)) {
        break;
      }
    }
    if (result.status == RunStatus::kFailed) break;
    uav = next;
  }
  result.steps = k;
  result.final_time = k * dt;
  return result;
}

}  // namespace avoidlab
