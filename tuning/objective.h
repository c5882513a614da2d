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
// Written as "3 s1 + s2 + 2 failure_rate + surrogate" ('*' optional).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/episode/episode.h"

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
  std::string ToString() const;  // canonical form, "3 s1 + 1 failure_rate"

  // Every term name for a scenario with `obstacles` obstacles.
  static std::vector<std::string> TermNames(int obstacles);

 private:
  std::vector<ObjectiveTerm> terms_;
};

// The loss of one term over `runs` (name as in TermNames).
double TermLoss(std::string_view name, const std::vector<EpisodeResult>& runs);

}  // namespace avoidlab
