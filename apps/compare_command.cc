// `avoidlab compare --config FILE`: the variants of a comparison config on
// common random numbers, the report and (with --plots) its figures.

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "avoidlab/apps/commands.h"
#include "avoidlab/apps/output_flags.h"
#include "avoidlab/apps/plot_scripts.h"
#include "avoidlab/comparison/compare_plan.h"
#include "avoidlab/comparison/compare_report.h"
#include "avoidlab/comparison/compare_study.h"
#include "avoidlab/comparison/tune_variants.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/stop_signal.h"
#include "avoidlab/study/study_directory.h"

namespace avoidlab {
int CompareCommand(const SharedFlags& flags, const CompareFlags& /*compare*/,
                   const nlohmann::json& invocation) {
  if (flags.config_file.empty()) {
    return BadInput(Status::Error(
        "--config: compare needs a comparison config with a [compare] "
        "section (see experiments/studies/compare_*.toml)"));
  }
  ComparePlan plan;
  if (Status s = LoadComparePlan(
          flags.config_file,
          [&flags](Config& c) { return ApplyCommandLine(flags, c); }, plan);
      !s.ok()) {
    return BadInput(s);
  }
  if (Status s = PreflightComparison(plan, plan.base.monte_carlo.threads);
      !s.ok()) {
    return BadInput(s);
  }
  std::vector<VariantTuning> tunings;
  if (Status s = PlanVariantTunings(plan, tunings); !s.ok()) {
    return BadInput(
        Status::Error(fmt::format("{}: {}", flags.config_file, s.reason())));
  }
  StudyDirectory dir(OutputDirectory(flags, "compare"), OutputKind::kCompare);
  if (Status s = PrepareOut(flags, dir); !s.ok()) return BadInput(s);
  InstallStopHandlers(CommandLabel("compare"));

  // Tune, then compare: the studies' journals in out/tuning are resumed by
  // a re-run of the same command (--force starts them over).
  const std::filesystem::path tuning_dir = dir.path() / "tuning";
  if (!tunings.empty()) {
    std::error_code ec;
    if (flags.force) std::filesystem::remove_all(tuning_dir, ec);
    bool interrupted = false;
    if (Status s = TuneVariants(tuning_dir, tunings, plan,
                                {flags.quiet, StopRequested}, interrupted);
        !s.ok()) {
      return Failure(s);
    }
    if (interrupted) {
      std::cerr << CommandLabel("compare") << ": interrupted while tuning; the "
                   "journals in "
                << tuning_dir.string()
                << " keep every finished evaluation: run the same command "
                   "again to continue\n";
      return StopExitStatus();
    }
  }

  Manifest manifest(plan.base, invocation);
  CompareRunOptions options;
  options.threads = plan.base.monte_carlo.threads;
  options.quiet = flags.quiet;
  options.stop_requested = StopRequested;
  CompareOutcome outcome = RunComparison(plan, options);
  if (outcome.interrupted) {
    // The variants ran different numbers of runs: nothing paired exists.
    std::cerr << CommandLabel("compare") << ": interrupted; nothing written (a "
                 "comparison pairs every variant on the same runs, so run "
                 "it again)\n";
    return StopExitStatus();
  }
  for (const VariantTuning& t : tunings) {
    outcome.tuning.push_back({t.name, t.dir.string(), t.summary});
  }
  const CompareTables tables = BuildTables(plan, outcome);
  manifest.extra()["runs"] = outcome.runs;
  manifest.extra()["baseline"] = plan.baseline;
  nlohmann::json& compare = manifest.extra()["compare"];
  compare["source"] = plan.source;
  compare["mode"] = kCompareModeNames[static_cast<int>(plan.mode)];
  compare["baseline"] = plan.baseline;
  compare["stopping_rule"] = outcome.stopping_rule;
  for (const CompareVariant& v : plan.variants) {
    compare["variants"][v.name] = {{"description", v.description},
                                   {"overlays", v.overlays},
                                   {"sets", v.sets},
                                   {"config", ConfigToJson(v.config)}};
  }
  // The report and its manifest appear together or not at all.
  Status s = StageComparison(dir, plan, outcome, tables);
  if (s.ok()) s = dir.StageManifest(manifest, "complete", outcome.threads);
  if (s.ok()) s = dir.Commit();
  if (!s.ok()) {
    dir.RemoveEntries();  // what staging created (variant folders)
    return Failure(s);
  }
  const std::filesystem::path& out = dir.path();
  std::cout << ReportMarkdown(plan, outcome, tables);
  std::cout << "  wrote " << out.string()
            << "/{report.md,summary.json,manifest.json,bands.csv,paired.csv,"
               "estimation.csv,series_time.csv,series_tgo.csv,variants/}\n";
  if (flags.plots) RunPlotScript("make_all.py", {out.string()});
  return kExitOk;
}

}  // namespace avoidlab
