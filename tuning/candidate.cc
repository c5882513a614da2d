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
  c.monte_carlo.runs = runs.runs;
  std::vector<EpisodeResult> results = RunMonteCarlo(c, threads, callbacks);
  const ObjectiveValue v = plan.objective.Evaluate(results);
  e.objective = v.value;
  e.terms = v.terms;
  e.details = Details(runs.seed, results, runs.keep_flags);
  if (results_out) *results_out = std::move(results);
  return e;
}

}  // namespace avoidlab
