// `avoidlab tune`: the command-line side of a tuning study (flags, Ctrl-C,
// progress on stderr); the study itself is tuning/tuning_study.h.

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>

#include "avoidlab/cli/commands.h"
#include "avoidlab/cli/study_recording.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/study/progress_line.h"
#include "avoidlab/study/stop_signal.h"
#include "avoidlab/tuning/parameter_space.h"
#include "avoidlab/tuning/tuning_plan.h"
#include "avoidlab/tuning/tuning_study.h"

namespace avoidlab {
namespace {

int PrintTunables(const Config& config) {
  ParameterSpace space;
  const Status built = ParameterSpace::Build(config, space);
  auto selected = [&](const std::string& key) {
    for (const Parameter& p : space.parameters()) {
      if (p.key == key) return true;
    }
    return false;
  };
  std::cout << "Tunable parameters of this config (* = searched by "
               "tuning.parameters; d = in the default space):\n\n";
  std::cout << fmt::format("  {:<2} {:<34} {:>10}  {:<26} {:<16} {}\n", "",
                           "key", "value", "search bounds", "unit", "meaning");
  int inactive = 0;
  for (const ConfigKey& k : TunableKeys(config)) {
    if (!k.applies) {
      ++inactive;
      continue;
    }
    const Tunable& t = *k.tunable;
    const std::string mark =
        std::string(built.ok() && selected(k.key) ? "*" : " ") +
        (t.in_default_space ? "d" : " ");
    std::cout << fmt::format(
        "  {:<2} {:<34} {:>10}  {:<26} {:<16} {}\n", mark, k.key,
        k.default_value,
        SearchBoundsText(t.lo, t.hi, t.scale, k.type == "integer"), k.unit,
        k.doc);
  }
  if (inactive > 0) {
    std::cout << fmt::format(
        "\n{} more tunable(s) do not apply to this config (another estimator "
        "or option); `avoidlab config --keys` lists them all.\n",
        inactive);
  }
  std::cout << "\nBounds shown are the declared ones; [tuning.bounds] "
               "overrides them per key.\n";
  if (!built.ok()) {
    std::cerr << ProgramName() << ": error: " << built.reason() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

// "q_range=0.0012 a1=0.05 ..." (the last part of each key).
std::string ShortPoint(const std::vector<std::string>& keys,
                       const std::vector<double>& x) {
  std::string out;
  for (std::size_t i = 0; i < x.size() && i < keys.size(); ++i) {
    const std::string name = keys[i].substr(keys[i].rfind('.') + 1);
    out += fmt::format("{}{}={:.4g}", out.empty() ? "" : " ", name, x[i]);
  }
  return out;
}

}  // namespace

int TuneCommand(const SharedFlags& flags, const TuneFlags& tune,
                const nlohmann::json& invocation) {
  Config config;
  if (Status s = ResolveConfig(flags, config); !s.ok()) {
    std::cerr << ProgramName() << ": error: " << s.reason() << "\n";
    return kExitBadInput;
  }
  if (tune.list && !tune.resume.empty()) {
    std::cerr << ProgramName()
              << ": error: --list prints the tunables and runs "
                 "nothing; drop --resume "
              << tune.resume << "\n";
    return kExitBadInput;
  }
  if (tune.list) return PrintTunables(config);

  auto bad = [](const std::string& message) {
    std::cerr << ProgramName() << ": error: " << message << "\n";
    return kExitBadInput;
  };
  TuneRequest request;
  if (Status s = PlanTuning(config, request.plan); !s.ok())
    return bad(s.reason());
  std::filesystem::path out = OutputDirectory(flags, "tune");
  if (!tune.resume.empty()) {
    if (!flags.out.empty() && std::filesystem::path(flags.out) !=
                                  std::filesystem::path(tune.resume)) {
      return bad(
          fmt::format("--out {} and --resume {} name different "
                      "directories; --resume writes where it resumes",
                      flags.out, tune.resume));
    }
    out = tune.resume;
    if (!std::filesystem::is_directory(out)) {
      return bad(fmt::format("--resume {}: not a directory", tune.resume));
    }
  } else if (std::filesystem::exists(out) &&
             !std::filesystem::is_directory(out)) {
    return bad(
        fmt::format("--out {}: exists and is not a directory", out.string()));
  }
  request.out_dir = out;
  request.resume = !tune.resume.empty();
  request.invocation = invocation;

  const bool quiet = flags.quiet;
  std::vector<std::string> keys;
  for (const Parameter& p : request.plan.space.parameters())
    keys.push_back(p.key);
  long long replayed = 0;
  double last_best = std::numeric_limits<double>::infinity();
  std::unique_ptr<ProgressLine> runs_line;
  std::string runs_label;
  TuneCallbacks& cb = request.callbacks;
  cb.on_message = [quiet](const std::string& m) {
    if (!quiet) std::cerr << "tune: " << m << "\n";
  };
  cb.on_evaluation = [&](const EvaluationRecord& r, const SearchProgress& p) {
    if (p.replayed) {
      ++replayed;
      last_best = p.best->objective;
      return;
    }
    if (quiet) return;
    if (replayed > 0) {
      std::cerr << fmt::format(
          "tune: replayed {} evaluations from the journal\n", replayed);
      replayed = 0;
    }
    std::cerr << fmt::format(
        "tune: {}/{} objective {:.4f} | best {:.4f} (#{}) | {:.1f} s/eval, ETA "
        "{:.1f} min\n",
        p.evaluation, p.budget, r.objective, p.best->objective, p.best->index,
        p.seconds_per_evaluation, p.eta_seconds / 60.0);
    if (p.best->objective < last_best) {
      std::cerr << "      new best: " << ShortPoint(keys, p.best->physical)
                << "\n";
      last_best = p.best->objective;
    }
  };
  cb.on_runs = [&](const std::string& label, long long done, long long total) {
    if (!runs_line || label != runs_label) {
      runs_label = label;
      runs_line = std::make_unique<ProgressLine>(label, quiet);
    }
    runs_line->Update(done, total);
  };
  cb.stop_requested = [] { return StopRequested(); };

  TuningStudy study(std::move(request));
  bool bad_input = false;
  if (Status s = study.Prepare(bad_input); !s.ok()) {
    std::cerr << ProgramName() << ": " << (bad_input ? "error: " : "failed: ")
              << s.reason() << "\n";
    return bad_input ? kExitBadInput : kExitFailure;
  }
  // Ctrl-C or SIGTERM: the evaluation in flight finishes, the journal
  // stays intact, the partial report is written (exit 130 / 143).
  InstallStopHandlers(CommandLabel("tune"));
  StudyRecording recording(flags, "tune", out, config, invocation,
                           !tune.resume.empty());
  TuneOutcome outcome;
  const Status s = study.Run(outcome);
  if (!s.ok()) {
    std::cerr << ProgramName() << ": failed: " << s.reason() << "\n"
              << "  the journal in " << out.string()
              << " keeps every finished evaluation; fix the cause and "
                 "continue with --resume "
              << out.string() << "\n";
    return kExitFailure;
  }
  std::cout << outcome.report;
  std::cout << "Wrote " << out.string()
            << "/{report.md,summary.json,tuned.toml,journal.jsonl,"
               "manifest.json}\n";
  if (outcome.interrupted) {
    std::cerr << fmt::format(
        "{}: interrupted after {} evaluations; continue with "
        "--resume {} (same --config/--overlay/--set)\n",
        CommandLabel("tune"), outcome.evaluations, out.string());
    return StopExitStatus();
  }
  return kExitOk;
}

}  // namespace avoidlab
