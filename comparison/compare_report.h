#pragma once

// The files of `avoidlab compare --out DIR`: report.md (the tables a
// reviewer reads), summary.json (the same numbers), the declared tables
// bands.csv, paired.csv, gap.csv, estimation.csv
// (comparison/compare_tables.h), daa.csv (comparison/compare_daa.h),
// series_time.csv, series_tgo.csv (metrics/series_table.h), and per variant
// variants/<name>/runs.csv and timing.csv. manifest.json is written by the
// command. Every number comes from the CompareOutcome.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "avoidlab/comparison/compare_daa.h"
#include "avoidlab/comparison/compare_plan.h"
#include "avoidlab/comparison/compare_study.h"
#include "avoidlab/stats/paired_statistics.h"
#include "avoidlab/study/study_directory.h"
#include "avoidlab/study/summary.h"

namespace avoidlab {

// One success band of one variant: scope "obstacle1", "obstacle2", "all".
struct BandRow {
  std::string variant, scope;
  int band = 1;
  Proportion proportion;
};

// A variant against the baseline on the same runs: exact McNemar, the
// Newcombe interval of the difference, Holm-adjusted p over the family of
// every variant x S-1..S-5 for all obstacles (NaN outside the family).
struct PairedRow {
  std::string variant, scope;
  int band = 1;
  PairedCounts counts;
  PairedDifference difference;  // proportions, variant - baseline
  double p = 1.0;
  double p_holm = 1.0;
};

// Accuracy at a stated moment over the runs that reached it: RMSE of the
// inertial position error, the root mean Cramér-Rao bound and their ratio;
// the per-run ratio error / sqrt(trace CRLB): its median, 90th percentile
// and how many runs exceed 10 (a few lost runs set the RMSE, not these);
// and the root mean bearings-only bound over the runs that have one.
struct MomentRow {
  std::string variant, object, moment;
  long long runs = 0;
  double rmse = 0.0, bound = 0.0, efficiency = 0.0;
  double ratio_median = 0.0, ratio_p90 = 0.0;
  long long ratio_above10 = 0;
  double bearings_only_bound = 0.0;
  long long bearings_only_runs = 0;
};

struct CompareTables {
  std::vector<BandRow> bands;
  std::vector<PairedRow> paired;  // the reference left out
  // Every other variant against the perfect-information reference
  // (counts.only_baseline: the reference's); empty without it.
  std::vector<PairedRow> gap;
  std::vector<MomentRow> moments;
  std::vector<DaaRow> daa;
};

CompareTables BuildTables(const ComparePlan& plan,
                          const CompareOutcome& outcome);

std::string ReportMarkdown(const ComparePlan& plan,
                           const CompareOutcome& outcome,
                           const CompareTables& tables);
nlohmann::json CompareSummaryJson(const ComparePlan& plan,
                                  const CompareOutcome& outcome,
                                  const CompareTables& tables);

// Stages every file above (report.md and summary.json as given: the
// ReportMarkdown and CompareSummaryJson of the same outcome), and each
// variant's variants/NAME/runs.csv and timing.csv, in the comparison's
// directory (committed with its manifest).
Status StageComparison(StudyDirectory& dir, const ComparePlan& plan,
                       const CompareOutcome& outcome,
                       const CompareTables& tables, const std::string& report,
                       const nlohmann::json& summary);

}  // namespace avoidlab
