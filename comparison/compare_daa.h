#pragma once

// The detect-and-avoid measures of a comparison (daa.csv and report.md's
// section): per variant, how often the UAV entered an NMAC volume, how
// close it came, when guidance first avoided and what its prediction of
// the closest point of approach was worth then, and what avoiding cost in
// path and time; NMACs and extra path paired against the baseline on the
// same runs. Failed runs are left out: their flights were cut short.

#include <string>
#include <vector>

#include "avoidlab/common/not_a_number.h"
#include "avoidlab/comparison/compare_plan.h"
#include "avoidlab/comparison/compare_study.h"
#include "avoidlab/record/table.h"
#include "avoidlab/stats/paired_statistics.h"
#include "avoidlab/stats/wilson.h"

namespace avoidlab {

struct DaaRow {
  std::string variant;
  // Over the variant's flights (the runs that did not fail):
  Proportion nmac;  // flights with an NMAC (nmac_any)
  // NMAC share minus the baseline's (proportions) and its exact McNemar
  // p; NaN for the baseline itself.
  PairedDifference nmac_difference{kNaN, kNaN, kNaN};
  double nmac_p = kNaN;
  double separation_median = kNaN;  // min over obstacles of D_i / d_i
  double separation_min = kNaN;     // the smallest over the runs
  double hsep_median = kNaN;        // min over obstacles of hsep_min{i} [m]
  double first_avoidance_median = kNaN;    // [s]
  double commit_miss_error_median = kNaN;  // |commit_cpa_miss_err{i}| [m]
  double extra_path_mean = kNaN;           // [m]
  double extra_time_mean = kNaN;           // [s]
  // Mean extra path minus the baseline's on the runs both measured, its
  // 95 % t interval and two-sided paired-t p; NaN for the baseline.
  double extra_path_difference = kNaN, extra_path_lo = kNaN,
         extra_path_hi = kNaN, extra_path_p = kNaN;
};

std::vector<DaaRow> BuildDaaRows(const ComparePlan& plan,
                                 const CompareOutcome& outcome);

const TableSchema& DaaSchema();
Table DaaTable(const std::vector<DaaRow>& rows);

// report.md's section.
std::string DaaSection(const ComparePlan& plan,
                       const std::vector<DaaRow>& rows);

}  // namespace avoidlab
