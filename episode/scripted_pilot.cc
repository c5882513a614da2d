#include "avoidlab/episode/scripted_pilot.h"

#include <fmt/format.h>

#include <cmath>

namespace avoidlab {

ScriptedPilot::ScriptedPilot(const Config& config, const Scenario& world,
                             const RandomStreams& streams)
    : config_(config),
      world_(world),
      streams_(streams),
      last_step_(
          std::llround(config.scenario.scripted.duration / config.sim.dt)),
      max_steps_(std::llround(config.sim.time_limit / config.sim.dt)),
      process_sigma_(config.process_noise.StepSigma(config.sim.dt)) {}

Eigen::Vector3d ScriptedPilot::Command(long long, bool, const UavState&,
                                       const UavState&, const TrackBank&,
                                       EpisodeStep& step, EpisodeResult&) {
  step.obstacle_beliefs = &beliefs_;
  step.destination_belief = world_.destination;
  step.decision = nullptr;
  return Eigen::Vector3d::Zero();
}

bool ScriptedPilot::Done(long long k, bool, const UavState&,
                         EpisodeResult& result) {
  if (k >= last_step_) return true;
  if (k >= max_steps_) {
    result.status = RunStatus::kTimeout;
    result.reason = fmt::format(
        "sim.time_limit = {} s ends the run before "
        "scenario.scripted.duration",
        config_.sim.time_limit);
    return true;
  }
  return false;
}

UavState ScriptedPilot::Next(long long k, const UavState& uav,
                             const Eigen::Vector3d&) {
  UavState next;
  next.position = uav.position + uav.velocity * config_.sim.dt +
                  process_sigma_.cwiseProduct(
                      streams_.Normal3(Stream::kProcessNoise, 0, k));
  next.velocity = config_.scenario.scripted.OwnshipVelocity(
      static_cast<double>(k + 1) * config_.sim.dt);
  return next;
}

}  // namespace avoidlab
