#pragma once

// Tune, then compare (compare.tune_each, docs/compare.md, Tuned
// comparisons). Every variant is tuned first by an ordinary tuning study
// (tuning/tuning_study.h) with the comparison config's [tuning] section, so
// all variants get the same algorithm, budget and objective:
//   training runs    seed compare.tune_seed, runs 0..compare.tune_runs-1
//   validation runs  the comparison's own runs (monte_carlo.seed, runs
//                    0..monte_carlo.runs-1), which the searches never see
// A variant may change tuning.parameters and tuning.bounds (its estimator
// has its own tunables) and nothing else of [tuning]. The tuned parameters
// are then set in the variant's config and the comparison flies the tuned
// variants; each study's validation gives the untuned and tuned bands on
// the same runs.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "avoidlab/comparison/compare_plan.h"
#include "avoidlab/comparison/compare_study.h"
#include "avoidlab/tuning/tuning_plan.h"

namespace avoidlab {

struct VariantTuning {
  std::string name;  // the variant's
  TuningPlan plan;
  // After TuneVariants:
  std::filesystem::path dir;  // the study's directory
  nlohmann::json summary;     // its summary.json
  std::vector<double> tuned;  // the tuned point (physical)
};

// The study of every variant, checked before anything runs; every refusal
// names the key (compare.tune_seed, compare.variant[2] ..., tuning.*).
Status PlanVariantTunings(const ComparePlan& plan,
                          std::vector<VariantTuning>& tunings);

struct TuneVariantsOptions {
  bool quiet = false;
  std::function<bool()> stop_requested;
  // The comparison's output is in memory: `dir` is then the studies'
  // folder in it ("tuning").
  OutputFiles* memory = nullptr;
};

// Runs the studies in order into dir/<variant> (a journal found there is
// resumed, so an interrupted tuned comparison continues where it stopped),
// then sets each tuned point in its variant's config. `interrupted`: a
// study was stopped; the variants are left untuned.
Status TuneVariants(const std::filesystem::path& dir,
                    std::vector<VariantTuning>& tunings, ComparePlan& plan,
                    const TuneVariantsOptions& options, bool& interrupted);

// The report's section on the tuning of a tuned comparison (empty when the
// comparison was not tuned): per variant the budget, the training and
// validation objectives and the untuned and tuned bands on the
// comparison's runs; every pair of tuned variants on S-1 (the exact
// McNemar test, Holm over the pairs); then the tuned parameters.
std::string TunedVariantsMarkdown(const ComparePlan& plan,
                                  const CompareOutcome& outcome);
// The same numbers for summary.json.
nlohmann::json TunedVariantsJson(const std::vector<VariantTuningSummary>& t);

}  // namespace avoidlab
