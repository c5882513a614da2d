#pragma once

// The [tuning] section of a config: what `avoidlab tune` searches, against
// which objective, with which NLopt algorithm and budget, and where it is
// validated. The section is plain data, part of every Config so that one file
// feeds `tune`, `mc` and `reproduce` alike; its meaning (parameter space,
// objective, search) lives in tuning/, which also checks the names.

#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// Lower is better. Every term is a loss in [0, 1] (docs/tuning.md, Objective).
inline constexpr std::string_view kDefaultObjective =
    "3 s1 + s2 + s3 + s4 + s5 + 2 failure_rate + surrogate";

struct TuningOptions {
  std::string algorithm = "LN_SBPLX";
  std::string local_algorithm;  // for G_MLSL / GN_MLSL (and _LDS)
  // Key paths, or "default" for the default space of the configured
  // estimators (several entries combine).
  std::vector<std::string> parameters = {"default"};
  BoundsOverrides bounds;  // per-parameter bounds and scale
  std::string objective = std::string(kDefaultObjective);
  long long max_evaluations = 100;  // search evaluations (budget)
  double max_time = 0.0;            // s of search, 0 = no limit
  double ftol_rel = 0.0;            // NLopt stopping tolerances, 0 = off
  double xtol_rel = 1e-3;
  double initial_step = 0.1;      // first step of local algorithms, unit box
  int starts = 1;                 // local searches from a low-discrepancy set
  long long random_seed = 1;      // stochastic algorithms (nlopt_srand, TPE)
  int tpe_startup = 10;           // TPE: evaluations before the model
  int tpe_candidates = 24;        // TPE: draws from the good density
  bool tpe_multivariate = false;  // TPE: one joint density
  // `key=value` settings used while searching only (e.g. a cheaper
  // propagator); validation and the reported bands use the config as is.
  std::vector<std::string> search_settings;
  // Racing (docs/tuning.md, Racing): a candidate is flown on the first
  // stages[0] training runs, then up to stages[1], ...; the last stage is
  // monte_carlo.runs. Empty: every candidate flies every training run.
  std::vector<long long> stages;
  double race_alpha = 0.05;  // stop a candidate worse with confidence 1 - it
  // Scenario families (docs/tuning.md, Scenario families): overlay files,
  // each applied to the config to make one training scenario; the
  // objective is the weighted sum over them. Empty: the config alone.
  std::vector<std::string> scenarios;
  std::vector<double> scenario_weights;  // empty: all 1
  // Overlays validated on but never searched on.
  std::vector<std::string> transfer;
  long long validation_runs = 1000;
  long long validation_seed = 1000001;

  void DescribeFields(FieldVisitor& v);
};

}  // namespace avoidlab
