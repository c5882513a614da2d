// `avoidlab compare --config FILE`: the variants of a comparison config on
// common random numbers, the report and (with --plots) its figures.

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "apps/commands.h"
#include "apps/output_flags.h"
#include "apps/plot_scripts.h"
#include "comparison/compare_plan.h"
#include "comparison/compare_report.h"
#include "comparison/compare_study.h"
#include "sim/config_io.h"
#include "sim/output_directory.h"
#include "sim/output_files.h"
#include "sim/stop_signal.h"
#include "sim/study.h"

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
  const std::filesystem::path out = OutputDirectory(flags, "compare");
  const std::vector<std::string> owned = {
      "report.md",      "summary.json",    "manifest.json",
      "bands.csv",      "paired.csv",      "estimation.csv",
      "series_time.csv", "series_tgo.csv", "variants",
      "plots"};
  if (Status s = PrepareOut(flags, out, "compare", owned); !s.ok()) {
    return BadInput(s);
  }
  InstallStopHandlers("avoidlab compare");

  const std::string started = UtcTimestamp(std::chrono::system_clock::now());
  CompareRunOptions options;
  options.threads = plan.base.monte_carlo.threads;
  options.quiet = flags.quiet;
  options.stop_requested = StopRequested;
  const CompareOutcome outcome = RunComparison(plan, options);
  if (outcome.interrupted) {
    // The variants ran different numbers of runs: nothing paired exists.
    std::cerr << "avoidlab compare: interrupted; nothing written (a "
                 "comparison pairs every variant on the same runs, so run "
                 "it again)\n";
    return StopExitStatus();
  }
  const CompareTables tables = BuildTables(plan, outcome);
  // A write that fails half-way removes the whole set: no report without
  // its manifest is left to look complete.
  auto failed = [&](const Status& s) {
    RemoveEntries(out, owned);
    return Failure(s);
  };
  if (Status s = WriteComparison(out, plan, outcome, tables); !s.ok()) {
    return failed(s);
  }
  nlohmann::json manifest = MakeManifest(
      plan.base, invocation, outcome.threads, started,
      UtcTimestamp(std::chrono::system_clock::now()), outcome.wall_seconds);
  manifest["status"] = "complete";
  manifest["runs"] = outcome.runs;
  manifest["baseline"] = plan.baseline;
  manifest["compare"]["source"] = plan.source;
  manifest["compare"]["mode"] = kCompareModeNames[static_cast<int>(plan.mode)];
  manifest["compare"]["baseline"] = plan.baseline;
  manifest["compare"]["stopping_rule"] = outcome.stopping_rule;
  for (const CompareVariant& v : plan.variants) {
    manifest["compare"]["variants"][v.name] = {
        {"description", v.description},
        {"overlays", v.overlays},
        {"sets", v.sets},
        {"config", ConfigToJson(v.config)}};
  }
  if (Status s =
          WriteFileAtomic(out / "manifest.json", manifest.dump(2) + "\n");
      !s.ok()) {
    return failed(s);
  }
  std::cout << ReportMarkdown(plan, outcome, tables);
  std::cout << "  wrote " << out.string()
            << "/{report.md,summary.json,manifest.json,bands.csv,paired.csv,"
               "estimation.csv,series_time.csv,series_tgo.csv,variants/}\n";
  if (flags.plots) RunPlotScript("make_all.py", {out.string()});
  return kExitOk;
}

}  // namespace avoidlab
