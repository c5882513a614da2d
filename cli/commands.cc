#include "avoidlab/cli/commands.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <filesystem>
#include <iostream>

#include "avoidlab/cli/output_flags.h"
#include "avoidlab/cli/plot_scripts.h"
#include "avoidlab/cli/study_recording.h"
#include "avoidlab/comparison/declared_tables.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/episode/bearing_log_recorder.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/episode/observer_fan_out.h"
#include "avoidlab/episode/trace_writer.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/study/reproduction.h"
#include "avoidlab/study/stop_signal.h"
#include "avoidlab/study/study.h"
#include "avoidlab/study/study_directory.h"
#include "avoidlab/study/study_report.h"

namespace avoidlab {
namespace {

// --record-log FILE: a file (not a directory) in an existing directory,
// checked before the episode runs.
Status CheckRecordLogPath(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return Status::Error(
        fmt::format("--record-log {}: is a directory", path.string()));
  }
  const std::filesystem::path parent =
      path.has_parent_path() ? path.parent_path() : ".";
  if (!std::filesystem::is_directory(parent, ec)) {
    return Status::Error(fmt::format("--record-log {}: no directory {}",
                                     path.string(), parent.string()));
  }
  return Status::Ok();
}

}  // namespace

int RunCommand(const SharedFlags& flags, const RunFlags& run,
               const nlohmann::json& invocation) {
  Config config;
  if (Status s = ResolveConfig(flags, config); !s.ok()) return BadInput(s);
  if (run.run_index < 0) {
    return BadInput(Status::Error("--run-index must be >= 0"));
  }
  if (!run.record_log.empty()) {
    if (Status s = CheckRecordLogPath(run.record_log); !s.ok()) {
      return BadInput(s);
    }
    // A bearing log holds each object's truth once (docs/replay.md).
    if (config.scenario.motion_model().moves()) {
      return BadInput(Status::Error(fmt::format(
          "--record-log: a bearing log holds still objects only, and "
          "scenario.object_motion is {}",
          kObjectMotionNames[static_cast<std::size_t>(
              config.scenario.object_motion)])));
    }
  }
  StudyDirectory dir;
  if (Status s = StartSingleRunOutput(flags, config, OutputKind::kRun, dir);
      !s.ok()) {
    return BadInput(s);
  }
  const std::filesystem::path& out = dir.path();
  StudyRecording recording(flags, "run", out, config, invocation);
  recording.SetFallback("interrupted", "stopped before its outputs");

  Manifest manifest(config, invocation);
  manifest.extra()["run_index"] = run.run_index;
  TraceWriter trace;
  BearingLogRecorder log(config.sim.dt);
  ObserverFanOut observers{&trace, run.record_log.empty() ? nullptr : &log};
  const EpisodeResult result =
      RunEpisode(config, static_cast<std::uint64_t>(config.monte_carlo.seed),
                 static_cast<std::uint64_t>(run.run_index), &observers);
  if (StopRequested()) {
    std::cerr << CommandLabel("run") << ": interrupted; nothing written\n";
    return StopExitStatus();
  }

  const int obstacles = result.obstacle_count();
  nlohmann::json summary = SummaryToJson(Summarize({result}));
  summary["run_index"] = run.run_index;
  Status s = dir.Stage("trace.csv", trace.csv());
  // The bearing log goes with the set: written together or not at all.
  if (s.ok() && !run.record_log.empty()) {
    s = dir.Stage(std::filesystem::absolute(run.record_log).string(),
                  log.csv());
  }
  if (s.ok()) s = dir.StageRuns("runs.csv", {result}, {obstacles, false});
  if (s.ok()) s = dir.Stage("summary.json", summary.dump(2) + "\n");
  if (s.ok()) s = dir.StageManifest(manifest, "complete", 1);
  if (s.ok()) s = dir.Commit();
  if (!s.ok()) return Failure(s);

  std::cout << fmt::format(
      "run {} (seed {}): {}{}\n  flight {:.2f} s, destination miss {:.2f} m\n",
      run.run_index, config.monte_carlo.seed,
      kRunStatusNames[static_cast<int>(result.status)],
      result.reason.empty() ? "" : " (" + result.reason + ")",
      result.final_time, result.destination_miss);
  for (int i = 0; i < obstacles; ++i) {
    const ObstacleOutcome& o = result.obstacles[i];
    int best = 0;
    for (int b = kBandCount; b >= 1; --b) {
      if (BandSuccess(result, b, i)) best = b;
    }
    std::cout << fmt::format(
        "  obstacle {}: closest approach {:.2f} m = {:.1f}% of d at t={:.2f} "
        "s, smoothed estimate error there {:.2f} m; {}\n",
        i + 1, o.closest_approach, 100.0 * o.closest_approach / o.safety_radius,
        o.time_of_closest_approach, o.estimate_error_at_closest,
        best ? fmt::format("inside S-{}", best) : std::string("outside S-5"));
  }
  std::cout << "  wrote " << (out / "trace.csv").string() << "\n";
  if (!run.record_log.empty()) {
    std::cout << "  wrote the bearing log " << run.record_log << "\n";
  }
  if (flags.plots) {
    RunPlotScript("make_all.py", {"--trace", (out / "trace.csv").string()});
  }
  return kExitOk;
}

int MonteCarloCommand(const SharedFlags& flags,
                      const nlohmann::json& invocation) {
  Config config;
  if (Status s = ResolveConfig(flags, config); !s.ok()) return BadInput(s);
  if (Status s = PreflightMemory(
          config, {ResolveThreadCount(config.monte_carlo.threads)});
      !s.ok()) {
    return BadInput(s);
  }
  const bool resume = !flags.resume.empty();
  const std::filesystem::path out =
      resume ? std::filesystem::path(flags.resume)
             : std::filesystem::path(OutputDirectory(flags, "mc"));
  const StudyDirectory dir(out, OutputKind::kMc);
  if (Status s =
          resume ? CheckResumeDirectory(flags, dir) : PrepareOut(flags, dir);
      !s.ok()) {
    return BadInput(s);
  }
  InstallStopHandlers(CommandLabel("mc"));
  StudyRecording recording(flags, "mc", out, config, invocation, resume);
  StudyRequest request{config, "mc", out, flags.quiet, invocation, resume, {}};
  StudyOutcome outcome;
  bool bad_input = false;
  if (Status s = RunStudy(request, outcome, &bad_input); !s.ok()) {
    if (bad_input) recording.Discard();
    return bad_input ? BadInput(s) : Failure(s);
  }
  const std::string title =
      fmt::format("Monte Carlo: {} obstacle(s), {} guidance, {} runs, seed {}",
                  config.scenario.obstacles,
                  kGuidanceLawNames[static_cast<int>(config.guidance.law)],
                  config.monte_carlo.runs, config.monte_carlo.seed);
  if (outcome.interrupted) {
    std::cout << StudyReport(title + " - INTERRUPTED", outcome);
    std::cerr << fmt::format(
        "{}: interrupted after {} of {} runs; wrote {}/"
        "{{runs.partial.csv,summary.json,manifest.json}} (status "
        "interrupted); continue with --resume {} (same --config, --overlay, "
        "--set)\n",
        CommandLabel("mc"), outcome.results.size(), config.monte_carlo.runs,
        out.string(), out.string());
    return StopExitStatus();
  }
  if (outcome.resumed_runs > 0) {
    std::cerr << fmt::format("{}: resumed {} finished runs, ran {}\n",
                             CommandLabel("mc"), outcome.resumed_runs,
                             config.monte_carlo.runs - outcome.resumed_runs);
  }
  std::cout << StudyReport(title, outcome);
  std::cout << "  wrote " << out.string() << "/{runs.csv,summary.json,"
            << "manifest.json}\n";
  if (flags.plots) {
    const std::string plots = (out / "plots").string();
    if (Status s = EnsureDirectory(out / "plots"); !s.ok()) return Failure(s);
    RunPlotScript("closest_approach.py", {(out / "runs.csv").string(), "-o",
                                          plots + "/closest_approach.png"});
    if (config.metrics.enabled) {
      RunPlotScript("consistency.py", {(out / "series_time.csv").string(), "-o",
                                       plots + "/consistency_time.png"});
      RunPlotScript("rmse_crlb.py", {(out / "series_tgo.csv").string(), "-o",
                                     plots + "/rmse_crlb.png"});
    }
  }
  return kExitOk;
}

int ReproduceCommand(const SharedFlags& flags, const ReproduceFlags& reproduce,
                     const nlohmann::json& invocation) {
  ReproductionRequest request;
  if (Status s = ResolveConfig(flags, request.base); !s.ok()) {
    return BadInput(s);
  }
  request.tables = reproduce.tables;
  if (Status s = CheckReproduction(request); !s.ok()) return BadInput(s);
  const bool resume = !flags.resume.empty();
  const std::filesystem::path out =
      resume ? std::filesystem::path(flags.resume)
             : std::filesystem::path(OutputDirectory(flags, "reproduce"));
  const StudyDirectory dir(out, OutputKind::kReproduce);
  if (Status s =
          resume ? CheckResumeDirectory(flags, dir) : PrepareOut(flags, dir);
      !s.ok()) {
    return BadInput(s);
  }
  InstallStopHandlers(CommandLabel("reproduce"));
  StudyRecording recording(flags, "reproduce", out, request.base, invocation,
                           resume);
  request.out_dir = out;
  request.quiet = flags.quiet;
  request.resume = resume;
  request.invocation = invocation;
  request.on_table = [](const std::string& text) {
    std::cout << text << std::flush;
  };
  ReproductionOutcome outcome;
  bool bad_input = false;
  if (Status s = RunReproduction(request, outcome, &bad_input); !s.ok()) {
    if (bad_input) recording.Discard();
    return bad_input ? BadInput(s) : Failure(s);
  }
  if (outcome.interrupted) {
    const StudyOutcome& stopped = outcome.studies.back().outcome;
    std::cerr << fmt::format(
        "{}: interrupted in study {} ({} of {} runs); "
        "finished studies and that study's runs.partial.csv are in {}; "
        "continue with --resume {}\n",
        CommandLabel("reproduce"), outcome.interrupted_study,
        stopped.results.size(), request.base.monte_carlo.runs, out.string(),
        out.string());
    return StopExitStatus();
  }
  std::cout << "Wrote " << out.string() << "/{tables.txt,summary.json,"
            << "manifest.json} and one folder per study.\n";
  return kExitOk;
}

int ConfigCommand(const SharedFlags& flags, const ConfigFlags& config_flags) {
  Config config;
  if (Status s = ResolveConfig(flags, config); !s.ok()) return BadInput(s);
  if (config_flags.keys) {
    std::cout << ConfigKeysMarkdown(config);
  } else if (config_flags.columns) {
    std::cout << OutputColumnsMarkdown();
  } else {
    std::cout << DumpConfigToml(config);
  }
  return kExitOk;
}

int EstimatorsCommand() {
  Config defaults;
  const std::vector<ConfigKey> keys = ListConfigKeys(defaults);
  auto print_keys = [&](auto&& select) {
    for (const ConfigKey& k : keys) {
      if (!select(k.key)) continue;
      std::cout << fmt::format("    {:<40} {:<16} {}\n", k.key, k.default_value,
                               k.allowed);
    }
  };
  std::cout << "Estimators (config: estimator.obstacles, "
               "estimator.destination):\n";
  for (const EstimatorRegistration& e : RegisteredEstimators()) {
    std::cout << fmt::format("\n{}\n  {}\n", e.name, e.description);
    std::cout << "  shared beliefs it reads:"
              << (e.reads.empty() ? " none (only estimator.min_range)" : "")
              << "\n";
    for (SharedBelief group : e.reads) {
      std::string keys;
      for (std::string_view key : SharedBeliefKeys(group)) {
        keys += (keys.empty() ? "estimator." : ", ") + std::string(key);
      }
      std::cout << fmt::format(
          "    {:<18} {}\n", kSharedBeliefNames[static_cast<int>(group)], keys);
    }
    std::cout << fmt::format("  state: {}\n",
                             e.state == EstimatedState::kPosition
                                 ? "position (assumes the object stands still)"
                                 : "position and velocity (a moving object)");
    std::cout << fmt::format("  native components: {}\n",
                             fmt::join(e.native_components, ", "));
    std::cout << (e.sections.empty() ? "  own options: none\n"
                                     : "  own options:\n");
    for (const OptionsSection& section : e.sections) {
      const std::string prefix = "estimator." + section.name + ".";
      print_keys(
          [&](const std::string& key) { return key.rfind(prefix, 0) == 0; });
    }
  }
  std::cout << "\nShared filter beliefs, given to every estimator "
               "([estimator]; each applies when a track flies an estimator "
               "that reads it):\n";
  print_keys([](const std::string& key) {
    return key.rfind("estimator.", 0) == 0 &&
           key.find('.', std::string("estimator.").size()) == std::string::npos;
  });
  return kExitOk;
}

}  // namespace avoidlab
