#include "avoidlab/comparison/comparison.h"

#include <fmt/format.h>

#include "avoidlab/config/config_io.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/study_directory.h"

namespace avoidlab {

Status CheckComparison(ComparisonRequest& request) {
  const ComparePlan& plan = request.plan;
  if (Status s = PreflightComparison(plan, plan.base.monte_carlo.threads);
      !s.ok()) {
    return s;
  }
  request.tunings.clear();
  if (Status s = PlanVariantTunings(plan, request.tunings); !s.ok()) {
    return Status::Error(fmt::format("{}: {}", plan.source, s.reason()));
  }
  return Status::Ok();
}

Status RunComparisonStudy(ComparisonRequest& request, ComparisonResult& result,
                          bool* bad_input) {
  result = ComparisonResult{};
  if (bad_input) *bad_input = true;
  if (Status s = CheckComparison(request); !s.ok()) return s;
  if (bad_input) *bad_input = false;
  ComparePlan& plan = request.plan;
  StudyDirectory dir =
      request.memory ? StudyDirectory(request.memory, OutputKind::kCompare)
                     : StudyDirectory(request.out_dir, OutputKind::kCompare);

  // Tune, then compare: the studies' journals in out/tuning are resumed by
  // a re-run of the same command (restart_tuning starts them over).
  const std::filesystem::path tuning_dir =
      request.memory ? std::filesystem::path("tuning") : dir.path() / "tuning";
  result.tuning_dir = dir.Entry("tuning");
  if (!request.tunings.empty()) {
    if (request.restart_tuning && !request.memory) {
      std::error_code ec;
      std::filesystem::remove_all(tuning_dir, ec);
    }
    bool interrupted = false;
    if (Status s = TuneVariants(
            tuning_dir, request.tunings, plan,
            {request.quiet, request.stop_requested, request.memory},
            interrupted);
        !s.ok()) {
      return s;
    }
    if (interrupted) {
      result.interrupted = result.interrupted_while_tuning = true;
      return Status::Ok();
    }
  }

  Manifest manifest(plan.base, request.invocation);
  CompareRunOptions options;
  options.threads = plan.base.monte_carlo.threads;
  options.quiet = request.quiet;
  options.stop_requested = request.stop_requested;
  result.outcome = RunComparison(plan, options);
  CompareOutcome& outcome = result.outcome;
  if (outcome.interrupted) {
    result.interrupted = true;
    return Status::Ok();
  }
  for (const VariantTuning& t : request.tunings) {
    outcome.tuning.push_back({t.name, t.dir.string(), t.summary});
  }
  result.tables = BuildTables(plan, outcome);
  result.report = ReportMarkdown(plan, outcome, result.tables);
  result.summary = CompareSummaryJson(plan, outcome, result.tables);
  manifest.extra()["runs"] = outcome.runs;
  manifest.extra()["baseline"] = plan.baseline;
  if (!outcome.one_worker.empty()) {
    manifest.extra()["threads_note"] = outcome.one_worker;
  }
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
  Status s = StageComparison(dir, plan, outcome, result.tables, result.report,
                             result.summary);
  if (s.ok()) s = dir.StageManifest(manifest, "complete", outcome.threads);
  if (s.ok()) s = dir.Commit();
  if (!s.ok()) dir.RemoveEntries();  // what staging created (variant folders)
  return s;
}

}  // namespace avoidlab
