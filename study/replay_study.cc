#include "avoidlab/study/replay_study.h"

#include <fmt/format.h>

#include "avoidlab/config/config_io.h"
#include "avoidlab/episode/observer_fan_out.h"
#include "avoidlab/episode/replay.h"
#include "avoidlab/metrics/track_metrics_recorder.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/memory_preflight.h"

namespace avoidlab {
namespace {

nlohmann::json SkippedJson(const SkippedRows& skipped) {
  return {{"bearing_not_finite", skipped.bearing_not_finite},
          {"sigma_not_finite", skipped.sigma_not_finite}};
}

// The config a log replays under: the log header's object count and time
// step are the starting point, so a recorded log replays as it is; a
// resolved config that says otherwise is an error naming both.
Status ResolveReplayConfig(
    const std::string& log, const BearingLogHeader& header,
    const std::function<Status(const Config&, Config&)>& resolve,
    Config& config) {
  Config start;
  auto stated = [&](std::string_view key, const std::string& value) {
    if (Status s = ApplySetting(fmt::format("{}={}", key, value), start);
        !s.ok()) {
      return Status::Error(fmt::format("{}:1: the log header's {} = {}: {}",
                                       log, key, value, s.reason()));
    }
    return Status::Ok();
  };
  if (header.obstacles) {
    if (Status s =
            stated("scenario.obstacles", std::to_string(*header.obstacles));
        !s.ok()) {
      return s;
    }
  }
  if (header.dt) {
    if (Status s = stated("sim.dt", FormatReal(*header.dt)); !s.ok()) return s;
  }
  if (Status s = resolve(start, config); !s.ok()) return s;
  auto disagree = [&](std::string_view key, const std::string& logged,
                      const std::string& configured) {
    return Status::Error(fmt::format(
        "{}: the log was recorded with {} = {} (its header, line 1), but the "
        "config gives {} = {}; drop that setting to replay the log as "
        "recorded, or make them agree",
        log, key, logged, key, configured));
  };
  if (header.obstacles && config.scenario.obstacles != *header.obstacles) {
    return disagree("scenario.obstacles", std::to_string(*header.obstacles),
                    std::to_string(config.scenario.obstacles));
  }
  if (header.dt && config.sim.dt != *header.dt) {
    return disagree("sim.dt", FormatReal(*header.dt),
                    FormatReal(config.sim.dt));
  }
  // A log holds each object's truth once: its objects stand still.
  if (config.scenario.motion_model().moves()) {
    return Status::Error(fmt::format(
        "{}: a bearing log holds still objects only, and the config gives "
        "scenario.object_motion = {}; drop that setting to replay the log",
        log,
        kObjectMotionNames[static_cast<std::size_t>(
            config.scenario.object_motion)]));
  }
  // Perfect information (guidance on the truth, no tracks) has nothing to
  // replay: the log flies the UAV, the estimators are what a replay runs.
  if (config.sim.belief == BeliefSource::kTruth) {
    return Status::Error(fmt::format(
        "{}: sim.belief = \"truth\" (the perfect-information reference) "
        "runs no estimator, and a replay flies the log's UAV with its "
        "estimators only; allowed in a replay: \"estimated\" or "
        "\"truth_with_tracks\"",
        log));
  }
  // The log's UAV states and bearings are what the vehicle had: the
  // world's imperfections are in them already, or not at all.
  if (config.navigation.enabled()) {
    return Status::Error(fmt::format(
        "{}: navigation.* sets a navigation error, and a replay gives the "
        "estimators the log's own UAV states and bearings; drop the "
        "navigation settings to replay the log",
        log));
  }
  if (config.camera.imperfect()) {
    return Status::Error(fmt::format(
        "{}: camera.latency_s, detection_probability, detection_range_m, "
        "image_pixels or false_alarm_rate is set, and a replay takes the "
        "log's bearings as they are; drop those settings to replay the log",
        log));
  }
  if (config.association.enabled()) {
    return Status::Error(fmt::format(
        "{}: association.method = \"{}\" needs the simulated camera's "
        "detections, and a log holds each object's labelled bearing; set "
        "association.method = \"perfect\" to replay the log",
        log,
        kAssociationMethodNames[static_cast<std::size_t>(
            config.association.method)]));
  }
  return Status::Ok();
}

}  // namespace

std::string SkippedRowsText(const SkippedRows& skipped) {
  if (skipped.total() == 0) return "no rows skipped";
  std::string text = fmt::format("{} row(s) skipped:", skipped.total());
  std::string sep = " ";
  if (skipped.bearing_not_finite > 0) {
    text += fmt::format(
        "{}{} with a non-finite azimuth or elevation (first "
        "at line {})",
        sep, skipped.bearing_not_finite, skipped.first_bearing_line);
    sep = ", ";
  }
  if (skipped.sigma_not_finite > 0) {
    text += fmt::format("{}{} with a non-finite sigma (first at line {})", sep,
                        skipped.sigma_not_finite, skipped.first_sigma_line);
  }
  return text;
}

Status PrepareReplay(
    const std::string& path,
    const std::function<Status(const Config& start, Config& config)>& resolve,
    double range_guess, ReplayInput& input) {
  std::string text;
  if (Status s = ReadBearingLogText(path, text); !s.ok()) return s;
  BearingLogHeader header;
  if (Status s = ParseBearingLogHeader(text, path, header); !s.ok()) return s;
  ReplayInput result;
  result.log_name = path;
  if (Status s = ResolveReplayConfig(path, header, resolve, result.config);
      !s.ok()) {
    return s;
  }
  // The whole log is checked before the output is touched.
  BearingLogOptions options;
  options.dt = result.config.sim.dt;
  options.obstacles = result.config.scenario.obstacles;
  options.default_range_guess = range_guess;
  options.max_step = kMaxStepsPerRun;
  if (Status s = ParseBearingLog(text, path, options, result.log); !s.ok()) {
    return s;
  }
  if (Status s = PreflightMemory(result.config, {1, 1, /*with_trace=*/true});
      !s.ok()) {
    return s;
  }
  input = std::move(result);
  return Status::Ok();
}

Status RunReplayStudy(const ReplayInput& input, StudyDirectory& dir,
                      const nlohmann::json& invocation,
                      const std::function<bool()>& stop_requested,
                      ReplayOutcome& outcome) {
  const Config& config = input.config;
  Manifest manifest(config, invocation);
  manifest.extra()["log"] = input.log_name;
  manifest.extra()["log_steps"] = input.log.steps.size();
  manifest.extra()["skipped_rows"] = SkippedJson(input.log.skipped);
  TrackMetricsRecorder metrics(config);
  ObserverFanOut observers{&outcome.trace, &metrics};
  outcome.result = ReplayLog(config, input.log, &observers);
  metrics.StoreMetrics(outcome.result);
  DropMetricsWithoutTruth(input.log, outcome.result);
  if (stop_requested && stop_requested()) {
    outcome.interrupted = true;
    return Status::Ok();
  }
  Status s = dir.Stage("trace.csv", outcome.trace.csv());
  if (s.ok()) {
    s = dir.StageRuns("runs.csv", {outcome.result},
                      {outcome.result.obstacle_count(), /*with_metrics=*/true});
  }
  if (s.ok()) s = dir.StageManifest(manifest, "complete", 1);
  if (s.ok()) s = dir.Commit();
  return s;
}

}  // namespace avoidlab
