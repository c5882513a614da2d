#pragma once

// `avoidlab compare`: every variant of a plan on the same run indices
// (common random numbers), optionally in sequential batches until every
// interval of interest is narrow enough or the run budget is spent; then
// the statistics of the report (comparison/compare_report.h).

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "avoidlab/comparison/compare_plan.h"
#include "avoidlab/metrics/series_aggregate.h"
#include "avoidlab/record/run_record.h"
#include "avoidlab/study/summary.h"

namespace avoidlab {

struct VariantOutcome {
  std::string name;
  std::vector<EpisodeResult> results;  // run order; per-step series released
  std::optional<SeriesAggregate> aggregate;
  StudySummary summary;
  double wall_seconds = 0.0;
};

// compare.tune_each: one variant's tuning study (comparison/tune_variants.h).
struct VariantTuningSummary {
  std::string name;
  std::string dir;         // the study's directory
  nlohmann::json summary;  // its summary.json
};

struct CompareOutcome {
  std::vector<VariantOutcome> variants;      // plan order
  std::vector<VariantTuningSummary> tuning;  // plan order; empty untuned
  long long runs = 0;                        // per variant
  int batches = 0;
  int threads = 1;
  // The variants whose runs fly on one worker, and why (StudyThreadCount).
  std::vector<std::string> one_worker;
  // Why the study stopped: "fixed run count", "every interval narrower than
  // W points after N runs", "run budget of N spent (widest interval W)".
  std::string stopping_rule;
  double widest_interval = 0.0;  // percentage points, at the stop
  double wall_seconds = 0.0;
  // Stopped by stop_requested: the variants ran unequal numbers of runs,
  // so nothing paired can be reported.
  bool interrupted = false;
};

struct CompareRunOptions {
  int threads = 0;
  bool quiet = false;
  std::function<bool()> stop_requested;  // read before each run starts
};

// The runner's memory preflight (study/memory_preflight.h): every
// variant's results are held until the paired report is written, on
// `threads` workers (0 = all cores). Bad input when refused.
Status PreflightComparison(const ComparePlan& plan, int threads);

CompareOutcome RunComparison(const ComparePlan& plan,
                             const CompareRunOptions& options);

// The success indicators of band `band` (1..5) for obstacle `obstacle`
// (-1 = all obstacles) over the runs, in run order.
std::vector<bool> BandIndicators(const std::vector<EpisodeResult>& results,
                                 int band, int obstacle);

// The widest interval of interest in percentage points: every variant's
// Wilson interval of S-1..S-5 (all obstacles) and every paired difference
// against the baseline; the perfect-information reference (`reference`,
// -1: none) does not hold the study up.
double WidestIntervalOfInterest(const std::vector<VariantOutcome>& variants,
                                int baseline, int reference = -1);

}  // namespace avoidlab
