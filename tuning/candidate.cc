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

Evaluation EvaluateCandidate(const TuningPlan& plan, const Config& base,
                             const std::vector<double>& physical,
                             const CandidateRuns& runs,
                             const MonteCarloCallbacks& callbacks,
                             std::vector<EpisodeResult>* results_out) {
  Evaluation e;
  Config c = base;
  const int threads = ResolveThreadCount(runs.threads);
  Status s = plan.space.Apply(physical, c);
  // A candidate whose memory would not fit (a smoother window searched
  // upwards) is invalid like one outside its ranges.
  if (s.ok()) {
    Config sized = c;
    sized.monte_carlo.runs = runs.runs;
    s = PreflightMemory(sized, {threads});
  }
  if (!s.ok()) {
    e.objective = plan.objective.Worst();
    for (const ObjectiveTerm& t : plan.objective.terms()) {
      e.terms.emplace_back(t.name, 1.0);
    }
    e.details["invalid"] = s.reason();
    return e;
  }
  c.monte_carlo.seed = runs.seed;
  std::vector<EpisodeResult> results;
  const FlyRuns fly = [&](long long first, long long count) {
    c.monte_carlo.runs = count;
    MonteCarloCallbacks stage_callbacks = callbacks;
    if (callbacks.on_progress) {
      stage_callbacks.on_progress = [&callbacks, first, &runs](long long d,
                                                               long long) {
        callbacks.on_progress(first + d, runs.runs);
      };
    }
    std::vector<EpisodeResult> more =
        RunMonteCarlo(c, threads, stage_callbacks, first);
    std::vector<double> losses = plan.objective.RunLosses(more);
    for (EpisodeResult& r : more) results.push_back(std::move(r));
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
  const ObjectiveValue v = plan.objective.Evaluate(results);
  e.objective = race.stopped_value.value_or(v.value);
  e.terms = v.terms;  // over the runs flown
  e.details = Details(runs.seed, results, runs.keep_flags);
  double cpu_seconds = 0.0;
  long long track_steps = 0;
  for (const EpisodeResult& r : results) {
    cpu_seconds += r.run_cpu_seconds;
    track_steps += r.track_steps;
  }
  if (track_steps > 0) e.cpu_us_per_track_step = 1e6 * cpu_seconds / track_steps;
  if (racing) {
    nlohmann::json looks = nlohmann::json::array();
    for (const RaceLook& look : race.looks) looks.push_back(look.ToJson());
    e.details["race"] = {{"looks", looks},
                         {"stopped", race.stopped_value.has_value()},
                         {"objective_on_runs_flown", v.value}};
  }
  if (runs.keep_losses && !race.stopped_value) {
    e.details["run_losses"] = race.losses;
  }
  if (results_out) *results_out = std::move(results);
  return e;
}

}  // namespace avoidlab
