#include "avoidlab/config/config.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab {

void Config::DescribeFields(FieldVisitor& v) {
  v.Section("sim", "Time step, time limit and belief source.",
            [this](FieldVisitor& s) { sim.DescribeFields(s); });
  v.Section("scenario", "The random encounter (paper Test Environment).",
            [this](FieldVisitor& s) { scenario.DescribeFields(s); });
  v.Section("uav", "UAV kinematics.",
            [this](FieldVisitor& s) { uav.DescribeFields(s); });
  v.Section("camera", "The world's camera (eq 16-17).",
            [this](FieldVisitor& s) { camera.DescribeFields(s); });
  v.Section("navigation",
            "The UAV's navigation error: the estimators and guidance believe "
            "the UAV's own state with this error while the truth flies on "
            "(docs/world.md, Navigation error).",
            [this](FieldVisitor& s) { navigation.DescribeFields(s); });
  v.Section("association",
            "How the camera's detections reach the tracks: perfect labels "
            "(the paper), or unlabelled detections gated, assigned (gnn, "
            "pda, jpda), started M of N and deleted "
            "(docs/world.md, False alarms and data association).",
            [this](FieldVisitor& s) { association.DescribeFields(s); });
  v.Section("process_noise",
            "The world's truth process noise (docs/NOTES.md §1.9).",
            [this](FieldVisitor& s) { process_noise.DescribeFields(s); });
  v.Section("estimator",
            "The spherical EKF and its own beliefs (eq 18-30); used for the "
            "obstacles and the destination.",
            [this](FieldVisitor& s) { estimator.DescribeFields(s); });
  v.Section("track", "Pre-run, re-initialisation and smoothing (Steps 4-7).",
            [this](FieldVisitor& s) { track.DescribeFields(s); });
  v.Section("guidance", "Collision cone, NGG/DGG and gains (eq 31-35).",
            [this](FieldVisitor& s) { guidance.DescribeFields(s); });
  v.Section("monte_carlo", "Runs, seed and threads.",
            [this](FieldVisitor& s) { monte_carlo.DescribeFields(s); });
  v.Section("metrics",
            "Per-step track metrics: NEES, NIS, sigma bounds, Cramér-Rao "
            "bound (`compare` turns them on).",
            [this](FieldVisitor& s) { metrics.DescribeFields(s); });
  v.Section("tuning",
            "`avoidlab tune`: parameters, objective, NLopt search, budget and "
            "held-out validation (other commands ignore it).",
            [this](FieldVisitor& s) { tuning.DescribeFields(s); });
  v.Section("compare",
            "`avoidlab compare`: the variants run on the same runs, the "
            "baseline they are tested against, the mode and the sequential "
            "stopping rule (other commands ignore it).",
            [this](FieldVisitor& s) { compare.DescribeFields(s); });
}

int Config::CameraPeriodSteps() const {
  return static_cast<int>(std::lround(1.0 / (camera.rate_hz * sim.dt)));
}

namespace {
// The most steps a bearing may be delayed: the buffer holds that many steps
// of every object's sightings (about 30 MB with 8 obstacles).
constexpr int kMaxLatencySteps = 100000;
}  // namespace

int Config::CameraLatencySteps() const {
  return static_cast<int>(std::lround(camera.latency_s / sim.dt));
}

Status Config::Validate() const {
  // The estimator names first: an unregistered one lists the registered.
  if (Status s = estimator.Validate(); !s.ok()) return s;
  Config copy = *this;
  if (Status s = CheckFieldRanges(
          "", [&copy](FieldVisitor& v) { copy.DescribeFields(v); });
      !s.ok()) {
    return s;
  }
  if (Status s = scenario.Validate(); !s.ok()) return s;
  if (Status s = association.Validate(); !s.ok()) return s;
  // Every count derived from a real value must fit its integer type before
  // any code rounds it: steps per run, camera period, bins.
  const double steps = sim.time_limit / sim.dt;
  if (!(steps <= kMaxStepsPerRun)) {
    return Status::Error(fmt::format(
        "sim.time_limit / sim.dt = {} / {} = {:.6g} steps: at most {} steps "
        "per run (raise sim.dt or lower sim.time_limit)",
        FormatReal(sim.time_limit), FormatReal(sim.dt), steps,
        kMaxStepsPerRun));
  }
  const double period = 1.0 / (camera.rate_hz * sim.dt);
  if (!(period <= kMaxStepsPerRun)) {
    return Status::Error(fmt::format(
        "camera.rate_hz = {}: the camera period 1/(camera.rate_hz * sim.dt) "
        "= {:.6g} steps is above {} (sim.dt = {})",
        FormatReal(camera.rate_hz), period, kMaxStepsPerRun,
        FormatReal(sim.dt)));
  }
  if (period < 1.0 - 1e-9 || std::abs(period - std::round(period)) > 1e-6) {
    return Status::Error(fmt::format(
        "camera.rate_hz = {}: 1/(camera.rate_hz * sim.dt) = {} must be a "
        "whole number of steps >= 1 (sim.dt = {})",
        FormatReal(camera.rate_hz), FormatReal(period), FormatReal(sim.dt)));
  }
  if (camera.latency_s > 0.0) {
    const double delay = camera.latency_s / sim.dt;
    if (camera.latency_s >= sim.time_limit) {
      return Status::Error(fmt::format(
          "camera.latency_s = {} must be below sim.time_limit = {}: no "
          "bearing would reach the tracks",
          FormatReal(camera.latency_s), FormatReal(sim.time_limit)));
    }
    if (delay > kMaxLatencySteps) {
      return Status::Error(fmt::format(
          "camera.latency_s = {}: latency_s / sim.dt = {:.6g} steps is above "
          "{} (the delayed bearings are held in memory)",
          FormatReal(camera.latency_s), delay, kMaxLatencySteps));
    }
    if (std::abs(delay - std::round(delay)) > 1e-6) {
      return Status::Error(fmt::format(
          "camera.latency_s = {}: latency_s / sim.dt = {} must be a whole "
          "number of steps (sim.dt = {})",
          FormatReal(camera.latency_s), FormatReal(delay), FormatReal(sim.dt)));
    }
  }
  if (track.prerun_duration >= sim.time_limit) {
    return Status::Error(fmt::format(
        "track.prerun_duration = {} must be below sim.time_limit = {}",
        FormatReal(track.prerun_duration), FormatReal(sim.time_limit)));
  }
  if (guidance.prerun_weave_acceleration > 0.0 &&
      scenario.family == EncounterFamily::kScripted) {
    return Status::Error(fmt::format(
        "guidance.prerun_weave_acceleration = {}: scenario.family = "
        "\"scripted\" flies its own heading schedule and has no pre-run "
        "weave; set it to 0",
        FormatReal(guidance.prerun_weave_acceleration)));
  }
  // Uncertainty-aware guidance on the velocity needs a velocity covariance:
  // an estimator of a still object has none.
  if (guidance.z_velocity > 0.0 && sim.belief == BeliefSource::kEstimated) {
    const EstimatorRegistration* e = FindEstimator(estimator.obstacles);
    if (e && e->state == EstimatedState::kPosition) {
      return Status::Error(fmt::format(
          "guidance.z_velocity = {} needs an estimate of the velocity and "
          "its covariance, and estimator.obstacles = \"{}\" estimates a "
          "still object's position: choose a moving-state estimator or set "
          "guidance.z_velocity = 0",
          FormatReal(guidance.z_velocity), estimator.obstacles));
    }
  }
  if (metrics.tgo_max / metrics.tgo_bin > 100000.0) {
    return Status::Error(fmt::format(
        "metrics.tgo_max / metrics.tgo_bin = {} / {}: at most 100000 "
        "time-to-go bins",
        FormatReal(metrics.tgo_max), FormatReal(metrics.tgo_bin)));
  }
  return Status::Ok();
}

}  // namespace avoidlab
