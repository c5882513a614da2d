#include "avoidlab/tuning/tuning_plan.h"

#include <fmt/format.h>

#include "avoidlab/config/config_io.h"
#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/monte_carlo.h"

namespace avoidlab {

int TuningPlan::training_scenarios() const {
  int n = 0;
  for (const TuningScenario& s : scenarios) n += !s.transfer;
  return n;
}

Status PlanTuning(const Config& config, TuningPlan& plan) {
  const TuningOptions& t = config.tuning;
  plan.config = config;
  if (Status s = ParameterSpace::Build(config, plan.space); !s.ok()) return s;
  if (Status s = Objective::Parse(t.objective, config.scenario.obstacles,
                                  "tuning.objective", plan.objective);
      !s.ok()) {
    return s;
  }

  if (Status s =
          PlanRace(t, config.monte_carlo.runs, plan.objective, plan.race);
      !s.ok()) {
    return s;
  }

  SearchOptions& search = plan.search;
  search.nlopt.algorithm = t.algorithm;
  search.nlopt.local_algorithm = t.local_algorithm;
  search.nlopt.max_evaluations = t.max_evaluations;
  search.nlopt.ftol_rel = t.ftol_rel;
  search.nlopt.xtol_rel = t.xtol_rel;
  search.nlopt.initial_step = t.initial_step;
  search.nlopt.random_seed = static_cast<unsigned long>(t.random_seed);
  search.starts = t.starts;
  search.max_time = t.max_time;
  search.tpe.startup = t.tpe_startup;
  search.tpe.candidates = t.tpe_candidates;
  search.tpe.multivariate = t.tpe_multivariate;
  if (Status s = CheckSearchOptions(search, plan.space.size()); !s.ok()) {
    return s;
  }
  if (t.starts > t.max_evaluations) {
    return Status::Error(fmt::format(
        "tuning.starts = {}: more local searches than tuning.max_evaluations "
        "= {}; each needs at least one evaluation",
        t.starts, t.max_evaluations));
  }
  if (t.starts > 1 && search.kind != AlgorithmKind::kLocal) {
    return Status::Error(fmt::format(
        "tuning.starts = {}: several starts apply to the local (LN_) "
        "algorithms; {} is global",
        t.starts, t.algorithm));
  }

  plan.search_config = config;
  if (Status s = ApplySearchSettings(t, plan.space, plan.search_config);
      !s.ok()) {
    return s;
  }
  // The estimation terms read the tracks' metrics: the search and the
  // validation measure them.
  if (plan.objective.NeedsMetrics()) {
    plan.config.metrics.enabled = true;
    plan.search_config.metrics.enabled = true;
  }
  if (Status s = PlanScenarios(plan.config, plan.search_config, plan.space,
                               plan.objective, plan.scenarios);
      !s.ok()) {
    return s;
  }

  // The validation re-evaluates the baseline and the best point.
  for (const TuningScenario& scenario : plan.scenarios) {
    Config validation = scenario.config;
    validation.monte_carlo.runs = t.validation_runs;
    // The untuned and the tuned validation studies are held at once.
    if (Status s = PreflightMemory(
            validation, {ResolveThreadCount(config.monte_carlo.threads), 2});
        !s.ok()) {
      return Status::Error("tuning.validation_runs: " + s.reason());
    }
  }
  if (t.validation_seed == config.monte_carlo.seed) {
    return Status::Error(fmt::format(
        "tuning.validation_seed = {} equals monte_carlo.seed: the validation "
        "runs (seed {}, runs 0..{}) would overlap the training runs (seed {}, "
        "runs 0..{}); choose another tuning.validation_seed or --seed",
        t.validation_seed, t.validation_seed, t.validation_runs - 1,
        config.monte_carlo.seed, config.monte_carlo.runs - 1));
  }
  return Status::Ok();
}

}  // namespace avoidlab
