// `avoidlab compare --config FILE`: the variants of a comparison config on
// common random numbers, the report and (with --plots) its figures.

#include <filesystem>
#include <iostream>

#include "avoidlab/cli/commands.h"
#include "avoidlab/cli/output_flags.h"
#include "avoidlab/cli/plot_scripts.h"
#include "avoidlab/cli/study_recording.h"
#include "avoidlab/comparison/comparison.h"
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
  ComparisonRequest request;
  if (Status s = LoadComparePlan(
          flags.config_file,
          [&flags](Config& c) { return ApplyCommandLine(flags, c); },
          request.plan);
      !s.ok()) {
    return BadInput(s);
  }
  if (Status s = CheckComparison(request); !s.ok()) return BadInput(s);
  StudyDirectory dir(OutputDirectory(flags, "compare"), OutputKind::kCompare);
  if (Status s = PrepareOut(flags, dir); !s.ok()) return BadInput(s);
  InstallStopHandlers(CommandLabel("compare"));
  StudyRecording recording(flags, "compare", dir.path(), request.plan.base,
                           invocation);
  request.out_dir = dir.path();
  request.quiet = flags.quiet;
  request.restart_tuning = flags.force;
  request.invocation = invocation;
  request.stop_requested = StopRequested;
  ComparisonResult result;
  bool bad_input = false;
  if (Status s = RunComparisonStudy(request, result, &bad_input); !s.ok()) {
    if (bad_input) recording.Discard();
    return bad_input ? BadInput(s) : Failure(s);
  }
  if (result.interrupted_while_tuning) {
    recording.SetFallback("interrupted", "stopped while tuning");
    std::cerr << CommandLabel("compare")
              << ": interrupted while tuning; the journals in "
              << result.tuning_dir
              << " keep every finished evaluation: run the same command "
                 "again to continue\n";
    return StopExitStatus();
  }
  if (result.interrupted) {
    recording.SetFallback("interrupted", "stopped before the variants ended");
    // The variants ran different numbers of runs: nothing paired exists.
    std::cerr << CommandLabel("compare")
              << ": interrupted; nothing written (a comparison pairs every "
                 "variant on the same runs, so run it again)\n";
    return StopExitStatus();
  }
  const std::filesystem::path& out = dir.path();
  std::cout << result.report;
  std::cout << "  wrote " << out.string()
            << "/{report.md,summary.json,manifest.json,bands.csv,paired.csv,"
               "gap.csv,estimation.csv,daa.csv,series_time.csv,"
               "series_tgo.csv,variants/}\n";
  if (flags.plots) RunPlotScript("make_all.py", {out.string()});
  return kExitOk;
}

}  // namespace avoidlab
