// `avoidlab replay LOG`: the configured estimators open loop over a
// recorded bearing log (docs/replay.md); trace.csv as `avoidlab run`
// writes it, runs.csv with the track metrics (errors only where the log
// has the truth), manifest.json.

#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "avoidlab/apps/commands.h"
#include "avoidlab/apps/output_flags.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/episode/bearing_log.h"
#include "avoidlab/episode/observer_fan_out.h"
#include "avoidlab/episode/replay.h"
#include "avoidlab/episode/trace_writer.h"
#include "avoidlab/metrics/track_metrics_recorder.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/stop_signal.h"
#include "avoidlab/study/study_directory.h"

namespace avoidlab {
namespace {

// "3 rows skipped (a real camera drops such frames): 2 with a non-finite
// bearing (first at line 12), 1 with a non-finite sigma (line 40)".
std::string SkippedText(const SkippedRows& skipped) {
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

nlohmann::json SkippedJson(const SkippedRows& skipped) {
  return {{"bearing_not_finite", skipped.bearing_not_finite},
          {"sigma_not_finite", skipped.sigma_not_finite}};
}

// The config a log replays under: the log header's object count and time
// step are the starting point, so a recorded log replays as it is; a
// --config, --overlay or --set that says otherwise is an error naming both.
Status ResolveReplayConfig(const SharedFlags& flags, const std::string& log,
                           const BearingLogHeader& header, Config& config) {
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
  if (Status s = ResolveConfig(flags, start, config); !s.ok()) return s;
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
  return Status::Ok();
}

}  // namespace

int ReplayCommand(const SharedFlags& flags, const ReplayFlags& replay,
                  const nlohmann::json& invocation) {
  std::string text;
  if (Status s = ReadBearingLogText(replay.log, text); !s.ok()) {
    return BadInput(s);
  }
  BearingLogHeader header;
  if (Status s = ParseBearingLogHeader(text, replay.log, header); !s.ok()) {
    return BadInput(s);
  }
  Config config;
  if (Status s = ResolveReplayConfig(flags, replay.log, header, config);
      !s.ok()) {
    return BadInput(s);
  }
  // The whole log is checked before the output directory is touched.
  BearingLogOptions options;
  options.dt = config.sim.dt;
  options.obstacles = config.scenario.obstacles;
  options.default_range_guess = replay.range_guess;
  options.max_step = kMaxStepsPerRun;
  BearingLog log;
  if (Status s = ParseBearingLog(text, replay.log, options, log); !s.ok()) {
    return BadInput(s);
  }
  StudyDirectory dir;
  if (Status s = StartSingleRunOutput(flags, config, OutputKind::kReplay, dir);
      !s.ok()) {
    return BadInput(s);
  }
  const std::filesystem::path& out = dir.path();

  Manifest manifest(config, invocation);
  manifest.extra()["log"] = replay.log;
  manifest.extra()["log_steps"] = log.steps.size();
  manifest.extra()["skipped_rows"] = SkippedJson(log.skipped);
  TraceWriter trace;
  TrackMetricsRecorder metrics(config);
  ObserverFanOut observers{&trace, &metrics};
  EpisodeResult result = ReplayLog(config, log, &observers);
  metrics.StoreMetrics(result);
  DropMetricsWithoutTruth(log, result);
  if (StopRequested()) {
    std::cerr << CommandLabel("replay") << ": interrupted; nothing written\n";
    return StopExitStatus();
  }

  Status s = dir.Stage("trace.csv", trace.csv());
  if (s.ok()) {
    s = dir.StageRuns("runs.csv", {result},
                      {result.obstacle_count(), /*with_metrics=*/true});
  }
  if (s.ok()) s = dir.StageManifest(manifest, "complete", 1);
  if (s.ok()) s = dir.Commit();
  if (!s.ok()) return Failure(s);

  int with_truth = 0;
  for (const auto& truth : log.truth) with_truth += truth.has_value();
  std::cout << fmt::format(
      "replay of {}: {} steps, t = {} .. {} s; {}\n  {}{}; truth for {} of "
      "{} objects\n",
      replay.log, log.steps.size(), log.steps.front().k * config.sim.dt,
      log.steps.back().k * config.sim.dt, SkippedText(log.skipped),
      kRunStatusNames[static_cast<int>(result.status)],
      result.reason.empty() ? "" : " (" + result.reason + ")", with_truth,
      log.object_count());
  std::cout << "  wrote " << out.string()
            << "/{trace.csv,runs.csv,manifest.json}\n";
  return kExitOk;
}

}  // namespace avoidlab
