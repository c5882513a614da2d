#pragma once

// The tuning objective: a weighted sum of named loss terms computed from one
// Monte Carlo batch, minimised. Every term is a loss in [0, 1] (0 is
// perfect), so the objective lies in [0, sum of weights]:
//   s1..s5          1 - fraction of runs in band S-k for every obstacle at
//                   once (paper Table 1; "both" for two obstacles)
//   s1_ob1..s5_ob2  the same for one obstacle
//   failure_rate    fraction of runs that failed numerically
//   timeout_rate    fraction of runs that timed out
//   miss            mean over runs of min(M / 10 m, 1); failed runs 1
//   surrogate       smooth closeness to the safety sphere (below), for
//                   local optimisers where success counts are flat
// surrogate: per run the mean over obstacles of
//   min(psi(D/d - 1) / psi(1), 1),  psi(e) = sqrt(1 + (e / 0.1)^2) - 1
// (a pseudo-Huber penalty with the width of band S-1), averaged with
// min((M / 10 m)^2, 1); a failed or timed-out run scores 1.
// Estimation terms (they turn metrics.enabled on; obstacles only, the
// per-run ratio r = error / sqrt(trace CRLB), docs/compare.md):
//   crlb_ratio      mean over runs x obstacles of min(max(r - 1, 0) / 9, 1)
//                   at 5 s to go: 0 at the bound, 1 at 10x or unmeasured
//   crlb_outliers   share of runs with r > 10 (or unmeasured) for some
//                   obstacle at 5 s to go or at the closest approach
//   rmse_crlb       1 - min(1, sqrt(mean CRLB) / RMSE) at 5 s to go over
//                   the runs that reached it (1 without any)
//   nees_coverage   1 - mean over runs x obstacles of the share of the
//                   closed-loop steps whose NEES lies inside its 95 %
//                   chi-square(3) interval (a failed run scores 1)
//   anees_band      1 - the fraction of post-pre-run steps whose ANEES over
//                   the runs lies inside its 95 % band, averaged over the
//                   obstacles (needs the runs' per-step series)
// Written as "3 s1 + s2 + 2 failure_rate + surrogate" ('*' optional).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/record/run_record.h"

namespace avoidlab {

struct ObjectiveTerm {
  double weight = 1.0;
  std::string name;
};

struct ObjectiveValue {
  double value = 0.0;
  // Each term's loss (unweighted), in the order of the expression.
  std::vector<std::pair<std::string, double>> terms;
};

class Objective {
 public:
  // Parses `text` (from `key`, for messages) for a scenario with
  // `obstacles` obstacles.
  static Status Parse(std::string_view text, int obstacles,
                      std::string_view key, Objective& objective);

  const std::vector<ObjectiveTerm>& terms() const { return terms_; }
  // The largest possible value (every loss 1): the score of a candidate
  // that cannot be evaluated.
  double Worst() const;
  ObjectiveValue Evaluate(const std::vector<EpisodeResult>& runs) const;
  // Each run's value of the objective alone. Without batch terms (below)
  // the objective of a batch is the mean of these, up to rounding; a batch
  // term contributes its value on the one run.
  std::vector<double> RunLosses(const std::vector<EpisodeResult>& runs) const;
  std::string ToString() const;  // canonical form, "3 s1 + 1 failure_rate"

  // Every term name for a scenario with `obstacles` obstacles.
  static std::vector<std::string> TermNames(int obstacles);
  // Some term reads the tracks' metrics (the estimation terms above).
  bool NeedsMetrics() const;
  static bool IsEstimationTerm(std::string_view name);
  // rmse_crlb and anees_band are statistics of the whole batch; every other
  // term is the mean of a per-run loss. The terms of this objective that
  // are not ("rmse_crlb, anees_band"; empty when none).
  std::string BatchTerms() const;

 private:
  std::vector<ObjectiveTerm> terms_;
};

// The loss of one term over `runs` (name as in TermNames).
double TermLoss(std::string_view name, const std::vector<EpisodeResult>& runs);

}  // namespace avoidlab
