#include "avoidlab/tuning/tuning_phases.h"

#include <fmt/format.h>

#include <stdexcept>

#include "avoidlab/record/runs_csv.h"
#include "avoidlab/tuning/tuning_study.h"

namespace avoidlab {

TuningRun::TuningRun(
    const TuningPlan& plan, const TuneCallbacks& callbacks, EvaluationLog& log,
    StudyDirectory& dir, int threads,
    std::map<std::string, std::vector<EpisodeResult>>& validation_runs)
    : plan_(plan),
      callbacks_(callbacks),
      log_(log),
      dir_(dir),
      threads_(threads),
      validation_runs_(validation_runs),
      start_(plan.space.StartPhysical()) {
  results_.plan = &plan;
  results_.threads = threads;
}

void TuningRun::Say(const std::string& message) const {
  if (callbacks_.on_message) callbacks_.on_message(message);
}

Evaluator TuningRun::MakeEvaluator(
    const std::vector<CandidateScenario>& scenarios, long long seed,
    long long runs, const std::string& label, const std::string& validation_dir,
    bool raced) {
  CandidateRuns set{seed, runs, threads_, !validation_dir.empty()};
  // Every evaluation keeps its per-run losses (the paired tests of a race
  // and of the validations use them, the study database stores them),
  // unless a term of the objective is a batch statistic: then there are
  // none.
  set.keep_losses = plan_.objective.BatchTerms().empty();
  if (raced && plan_.race.on()) {
    set.race = &plan_.race;
    set.incumbent = &incumbent_;
  }
  return [this, scenarios, set, label,
          validation_dir](const std::vector<double>& physical) {
    MonteCarloCallbacks mc;
    if (!label.empty() && callbacks_.on_runs) {
      mc.on_progress = [this, label](long long done, long long total) {
        callbacks_.on_runs(label, done, total);
      };
    }
    std::vector<EpisodeResult> results;
    Evaluation e =
        EvaluateCandidate(plan_, scenarios, physical, set, mc, &results);
    if (!validation_dir.empty() && !results.empty()) {
      // Written before the journal line, so a recorded validation always
      // has its runs.csv.
      const Config& base = *scenarios[0].base;
      if (Status s =
              dir_.Write("validation/" + validation_dir + "/runs.csv",
                         RunsCsv(results, {base.scenario.obstacles, false}));
          !s.ok()) {
        throw std::runtime_error(s.reason());
      }
      validation_runs_[validation_dir] = std::move(results);
    }
    return e;
  };
}

std::vector<CandidateScenario> TuningRun::Training(bool search_settings) const {
  std::vector<CandidateScenario> legs;
  for (const TuningScenario& s : plan_.scenarios) {
    if (s.transfer) continue;
    legs.push_back({search_settings ? &s.search_config : &s.config,
                    &s.objective, s.weight, s.name});
  }
  return legs;
}

std::optional<EvaluationRecord> TuningRun::Fixed(const std::string& phase,
                                                 const std::string& label,
                                                 const std::vector<double>& x,
                                                 const Evaluator& evaluate) {
  if (results_.interrupted) return std::nullopt;
  if (!log_.HasFixed(phase, label, x) && callbacks_.stop_requested &&
      callbacks_.stop_requested()) {
    results_.interrupted = true;
    return std::nullopt;
  }
  return log_.Fixed(phase, label, x, evaluate);
}

Status TuningRun::Baseline() {
  const long long seed = plan_.config.monte_carlo.seed;
  const long long runs = plan_.config.monte_carlo.runs;
  Say(fmt::format(
      "baseline: the config's values on the {} training runs (seed {})", runs,
      seed));
  results_.baseline_train =
      log_.Fixed("baseline", "untuned", start_,
                 MakeEvaluator(Training(true), seed, runs, "baseline", ""));
  ConsiderForIncumbent(results_.baseline_train, incumbent_);
  return Status::Ok();
}

Status TuningRun::Search() {
  const long long seed = plan_.config.monte_carlo.seed;
  const long long runs = plan_.config.monte_carlo.runs;
  Say(fmt::format(
      "search: {} over {} parameter(s), budget {} evaluations of {} runs",
      plan_.search.nlopt.algorithm, plan_.space.size(),
      plan_.search.nlopt.max_evaluations, runs));
  SearchCallbacks search_cb;
  // Every search evaluation, replayed or new and in the journal's order,
  // may become the incumbent, so a resumed race judges as the first did.
  search_cb.on_evaluation = [this](const EvaluationRecord& r,
                                   const SearchProgress& p) {
    ConsiderForIncumbent(r, incumbent_);
    if (callbacks_.on_evaluation) callbacks_.on_evaluation(r, p);
  };
  search_cb.stop_requested = callbacks_.stop_requested;
  // The search usually starts at the config's values, which the baseline
  // has just flown on the same runs with the same settings.
  const Evaluator train =
      MakeEvaluator(Training(true), seed, runs, "", "", /*raced=*/true);
  const EvaluationRecord& baseline = results_.baseline_train;
  const Evaluator search_evaluator = [&](const std::vector<double>& x) {
    if (x == start_) {
      Evaluation same{baseline.objective, baseline.terms, baseline.details};
      same.details["same_as_baseline"] = true;  // no run flown again
      return same;
    }
    return train(x);
  };
  results_.search =
      RunSearch(plan_.space, plan_.search, search_evaluator, log_, search_cb);
  const SearchResult& search = results_.search;
  results_.tuned_is_baseline =
      search.best < 0 ||
      !(search.evaluations[static_cast<std::size_t>(search.best)].objective <
        baseline.objective);
  results_.tuned_train =
      results_.tuned_is_baseline
          ? baseline
          : search.evaluations[static_cast<std::size_t>(search.best)];
  results_.interrupted = search.interrupted;
  return Status::Ok();
}

Status TuningRun::FinalTrain() {
  if (plan_.config.tuning.search_settings.empty() || results_.interrupted) {
    return Status::Ok();
  }
  const long long seed = plan_.config.monte_carlo.seed;
  const long long runs = plan_.config.monte_carlo.runs;
  Say("training runs with the config as is (without tuning.search_settings)");
  results_.baseline_final_train =
      Fixed("final_train", "untuned", start_,
            MakeEvaluator(Training(false), seed, runs, "untuned (train)", ""));
  results_.tuned_final_train =
      Fixed("final_train", "tuned", results_.tuned_train.physical,
            MakeEvaluator(Training(false), seed, runs, "tuned (train)", ""));
  return Status::Ok();
}

Status TuningRun::Validation() {
  const long long vseed = plan_.config.tuning.validation_seed;
  const long long vruns = plan_.config.tuning.validation_runs;
  const bool family = plan_.family();
  if (!results_.interrupted) {
    Say(fmt::format(
        "validation: untuned and tuned parameters on {} held-out runs (seed "
        "{}){}",
        vruns, vseed,
        family ? fmt::format(" of each of {} scenarios", plan_.scenarios.size())
               : ""));
  }
  // Every scenario, training then transfer, on its own: its bands, its
  // objective, its runs.csv.
  const std::vector<double> tuned = results_.tuned_train.physical;
  for (const TuningScenario& sc : plan_.scenarios) {
    ScenarioValidation& v = results_.validations.emplace_back();
    v.scenario = &sc;
    const std::vector<CandidateScenario> alone = {
        {&sc.config, &sc.objective, 1.0, ""}};
    const std::string prefix = family ? sc.name + ":" : "";
    const std::string dir = family ? sc.name + "/" : "";
    const std::string shown = family ? fmt::format(", {}", sc.name) : "";
    v.untuned =
        Fixed("validation", prefix + "untuned", start_,
              MakeEvaluator(alone, vseed, vruns,
                            fmt::format("untuned (validation{})", shown),
                            dir + "untuned"));
    v.tuned = Fixed("validation", prefix + "tuned", tuned,
                    MakeEvaluator(alone, vseed, vruns,
                                  fmt::format("tuned (validation{})", shown),
                                  dir + "tuned"));
  }
  if (results_.interrupted) {
    results_.baseline_final_train.reset();
    results_.tuned_final_train.reset();
    results_.validations.clear();
    return Status::Ok();
  }
  for (const ScenarioValidation& v : results_.validations) {
    for (const auto* r : {&*v.untuned, &*v.tuned}) {
      if (r->details.contains("invalid")) {
        return Status::Error(fmt::format(
            "the {} parameters are not valid with the config as is (without "
            "tuning.search_settings){}: {}",
            r->label, family ? " in scenario " + v.scenario->name : "",
            r->details["invalid"].get<std::string>()));
      }
    }
    results_.validation_seconds +=
        v.untuned->wall_seconds + v.tuned->wall_seconds;
  }
  return Status::Ok();
}

}  // namespace avoidlab
