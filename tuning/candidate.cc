#include "avoidlab/tuning/candidate.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/summary.h"

namespace avoidlab {
namespace {

std::string SuccessFlags(const std::vector<EpisodeResult>& results, int band) {
  std::string flags;
  flags.reserve(results.size());
  for (const EpisodeResult& r : results) {
    flags += BandSuccess(r, band, -1) ? '1' : '0';
  }
  return flags;
}

std::vector<long long> Counts(const std::array<Proportion, kBandCount>& p) {
  std::vector<long long> c;
  for (const Proportion& x : p) c.push_back(x.successes);
  return c;
}

nlohmann::json Details(long long seed,
                       const std::vector<EpisodeResult>& results,
                       bool keep_flags) {
  const StudySummary s = Summarize(results);
  nlohmann::json d;
  d["seed"] = seed;
  d["runs"] = s.runs;
  d["ok"] = s.ok;
  d["failed"] = s.failed;
  d["timeouts"] = s.timeouts;
  d["failure_reasons"] = s.failure_reasons;
  d["band_successes"]["all"] = Counts(s.all);
  for (std::size_t i = 0; i < s.bands.size(); ++i) {
    d["band_successes"][ObstacleKey(static_cast<int>(i) + 1)] =
        Counts(s.bands[i]);
  }
  nlohmann::json median = nlohmann::json::array();
  for (std::size_t i = 0; i < s.bands.size(); ++i) {
    const Distribution* q = s.Column(fmt::format("D{}_over_d", i + 1));
    median.push_back(q && std::isfinite(q->median) ? nlohmann::json(q->median)
                                                   : nlohmann::json(nullptr));
  }
  d["closest_approach_over_d_median"] = median;
  if (keep_flags) {
    for (int b = 1; b <= kBandCount; ++b) {
      d["success_flags"][BandKey(b)] = SuccessFlags(results, b);
    }
  }
  return d;
}

}  // namespace

Evaluation EvaluateCandidate(const TuningPlan& plan,
                             const std::vector<CandidateScenario>& scenarios,
                             const std::vector<double>& physical,
                             const CandidateRuns& runs,
                             const MonteCarloCallbacks& callbacks,
                             std::vector<EpisodeResult>* results_out) {
  Evaluation e;
  const int threads = ResolveThreadCount(runs.threads);
  const bool named = scenarios.size() > 1 || !scenarios.at(0).name.empty();
  double weights = 0.0;
  for (const CandidateScenario& sc : scenarios) weights += sc.weight;
  std::vector<Config> configs;
  Status s = Status::Ok();
  for (const CandidateScenario& sc : scenarios) {
    Config c = *sc.base;
    s = plan.space.Apply(physical, c);
    // A candidate whose memory would not fit (a smoother window searched
    // upwards) is invalid like one outside its ranges.
    if (s.ok()) {
      Config sized = c;
      sized.monte_carlo.runs = runs.runs;
      s = PreflightMemory(sized, {threads});
    }
    if (!s.ok()) {
      if (named) s = Status::Error(sc.name + ": " + s.reason());
      break;
    }
    c.monte_carlo.seed = runs.seed;
    configs.push_back(std::move(c));
  }
  if (!s.ok()) {
    e.objective = weights * plan.objective.Worst();
    for (const ObjectiveTerm& t : plan.objective.terms()) {
      e.terms.emplace_back(t.name, weights);
    }
    e.details["invalid"] = s.reason();
    return e;
  }
  std::vector<std::vector<EpisodeResult>> results(scenarios.size());
  // Runs [first, first + count) of every scenario; run i's loss is the
  // weighted sum of the scenarios' losses of run i.
  const FlyRuns fly = [&](long long first, long long count) {
    std::vector<double> losses;
    for (std::size_t k = 0; k < scenarios.size(); ++k) {
      Config& c = configs[k];
      c.monte_carlo.runs = count;
      MonteCarloCallbacks stage_callbacks = callbacks;
      if (callbacks.on_progress) {
        const long long before = static_cast<long long>(k) * runs.runs + first;
        const long long total =
            static_cast<long long>(scenarios.size()) * runs.runs;
        stage_callbacks.on_progress = [&callbacks, before, total](long long d,
                                                                  long long) {
          callbacks.on_progress(before + d, total);
        };
      }
      std::vector<EpisodeResult> more =
          RunMonteCarlo(c, threads, stage_callbacks, first);
      const std::vector<double> own = scenarios[k].objective->RunLosses(more);
      if (k == 0) {
        for (double x : own) losses.push_back(scenarios[k].weight * x);
      } else {
        for (std::size_t i = 0; i < own.size(); ++i) {
          losses[i] += scenarios[k].weight * own[i];
        }
      }
      for (EpisodeResult& r : more) results[k].push_back(std::move(r));
    }
    return losses;
  };
  const bool racing = runs.race && runs.race->on() && runs.incumbent &&
                      !runs.incumbent->empty();
  RaceOutcome race;
  if (racing) {
    race = RunRace(*runs.race, *runs.incumbent, fly);
  } else {
    race.losses = fly(0, runs.runs);
  }
  double value = 0.0;
  for (std::size_t k = 0; k < scenarios.size(); ++k) {
    const ObjectiveValue v = scenarios[k].objective->Evaluate(results[k]);
    const double w = scenarios[k].weight;
    value = k == 0 ? w * v.value : value + w * v.value;
    for (std::size_t j = 0; j < v.terms.size(); ++j) {
      if (k == 0) {
        e.terms.emplace_back(v.terms[j].first, w * v.terms[j].second);
      } else {
        e.terms[j].second += w * v.terms[j].second;
      }
    }
    if (named) {
      nlohmann::json d = Details(runs.seed, results[k], runs.keep_flags);
      d["objective"] = v.value;
      d["weight"] = w;
      e.details["scenarios"][scenarios[k].name] = std::move(d);
    }
  }
  e.objective = race.stopped_value.value_or(value);  // terms: runs flown
  if (named) {
    e.details["seed"] = runs.seed;
    e.details["runs"] = results[0].size();
  } else {
    e.details = Details(runs.seed, results[0], runs.keep_flags);
  }
  double cpu_seconds = 0.0;
  long long track_steps = 0;
  for (const std::vector<EpisodeResult>& rs : results) {
    for (const EpisodeResult& r : rs) {
      cpu_seconds += r.run_cpu_seconds;
      track_steps += r.track_steps;
    }
  }
  if (track_steps > 0)
    e.cpu_us_per_track_step = 1e6 * cpu_seconds / track_steps;
  if (racing) {
    nlohmann::json looks = nlohmann::json::array();
    for (const RaceLook& look : race.looks) looks.push_back(look.ToJson());
    e.details["race"] = {{"looks", looks},
                         {"stopped", race.stopped_value.has_value()},
                         {"objective_on_runs_flown", value}};
  }
  if (runs.keep_losses && !race.stopped_value) {
    e.details["run_losses"] = race.losses;
  }
  if (results_out) *results_out = std::move(results[0]);
  return e;
}

Evaluation EvaluateCandidate(const TuningPlan& plan, const Config& base,
                             const std::vector<double>& physical,
                             const CandidateRuns& runs,
                             const MonteCarloCallbacks& callbacks,
                             std::vector<EpisodeResult>* results_out) {
  return EvaluateCandidate(plan, {{&base, &plan.objective, 1.0, ""}}, physical,
                           runs, callbacks, results_out);
}

}  // namespace avoidlab
