#pragma once

// `avoidlab compare` end to end, into a directory or into memory: the
// plan's checks, compare.tune_each's tuning studies (tuning/ in the
// output; their journals resume), the variants on common random numbers
// (compare_study.h), and the files of compare_report.h with the manifest.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "avoidlab/comparison/compare_plan.h"
#include "avoidlab/comparison/compare_report.h"
#include "avoidlab/comparison/compare_study.h"
#include "avoidlab/comparison/tune_variants.h"
#include "avoidlab/study/output_files.h"

namespace avoidlab {

struct ComparisonRequest {
  ComparePlan plan;
  std::vector<VariantTuning> tunings;  // filled by CheckComparison
  std::filesystem::path out_dir;       // or, with `memory`, nothing
  OutputFiles* memory = nullptr;       // keep the files here instead
  bool quiet = false;
  // The tuning studies start over (--force) instead of resuming their
  // journals.
  bool restart_tuning = false;
  nlohmann::json invocation;
  std::function<bool()> stop_requested;  // read before each run starts
};

struct ComparisonResult {
  CompareOutcome outcome;
  CompareTables tables;
  std::string report;      // report.md
  nlohmann::json summary;  // summary.json
  // Stopped: while tuning (the journals in tuning_dir keep every finished
  // evaluation), or while comparing (nothing written: the variants ran
  // unequal numbers of runs).
  bool interrupted = false;
  bool interrupted_while_tuning = false;
  std::string tuning_dir;
};

// The checks before anything is written (bad input): the memory preflight
// and the tuning study of every variant (compare.tune_each).
Status CheckComparison(ComparisonRequest& request);

// CheckComparison, then the work; a non-ok status after the checks is a
// failed study or write (`bad_input` tells them apart).
Status RunComparisonStudy(ComparisonRequest& request, ComparisonResult& result,
                          bool* bad_input = nullptr);

}  // namespace avoidlab
