#pragma once

// The deterministic search over a parameter space: NLopt or TPE
// (tuning/tpe_sampler.h) in the unit box, optionally several local
// searches from Halton start points, stopped by
// the evaluation budget, the time budget, NLopt's tolerances or a request
// (Ctrl-C). Every evaluation goes through an EvaluationLog that appends it
// to the journal; on resume the log replays the recorded values into the
// same search, which then asks for the same points in the same order, so a
// resumed search ends where an uninterrupted one does.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "avoidlab/tuning/journal.h"
#include "avoidlab/tuning/nlopt_search.h"
#include "avoidlab/tuning/parameter_space.h"
#include "avoidlab/tuning/tpe_sampler.h"

namespace avoidlab {

// What one evaluation of a candidate gives.
struct Evaluation {
  double objective = 0.0;
  std::vector<std::pair<std::string, double>> terms;
  nlohmann::json details = nlohmann::json::object();
  double cpu_us_per_track_step = kNaN;  // measured
};
using Evaluator =
    std::function<Evaluation(const std::vector<double>& physical)>;

// Seconds from some fixed origin (a steady clock; tests inject their own).
using Clock = std::function<double()>;
Clock SteadyClock();

// The journal plus the replay of what it already holds.
class EvaluationLog {
 public:
  EvaluationLog(Journal* journal, std::vector<EvaluationRecord> recorded,
                Clock clock);

  // A fixed evaluation (phase, label) at a point: replayed if recorded,
  // else evaluated and appended.
  EvaluationRecord Fixed(const std::string& phase, const std::string& label,
                         const std::vector<double>& physical,
                         const Evaluator& evaluate);
  // The next search evaluation: the next recorded one if any (its unit
  // point must match bit for bit), else evaluated and appended. Throws
  // JournalMismatch when the journal does not match.
  EvaluationRecord Search(long long index, int start,
                          const std::vector<double>& unit,
                          const std::vector<double>& physical,
                          const Evaluator& evaluate, bool& replayed);
  bool HasFixed(const std::string& phase, const std::string& label,
                const std::vector<double>& physical) const;
  // Recorded search evaluations not yet replayed.
  long long pending_search() const;

 private:
  EvaluationRecord Evaluate(EvaluationRecord record, const Evaluator& evaluate);
  Journal* journal_;
  std::vector<EvaluationRecord> recorded_;
  std::vector<std::size_t> search_order_;  // indices of search records
  std::size_t next_search_ = 0;
  Clock clock_;
};

struct JournalMismatch : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct SearchOptions {
  // The algorithm by name (NLopt's, or kTpeAlgorithm); max_evaluations:
  // the whole budget; random_seed: also TPE's.
  NloptSettings nlopt;
  TpeSettings tpe;  // TPE only
  AlgorithmKind kind = AlgorithmKind::kLocal;
  int starts = 1;
  double max_time = 0.0;  // s of evaluation wall time, 0 = none
};

// Checks the algorithm for an n-dimensional search and sets options.kind:
// TPE (global, no local optimiser) or NLopt's (CheckNloptSettings).
Status CheckSearchOptions(SearchOptions& options, int n);

struct SearchProgress {
  long long evaluation = 0;  // this one's index
  long long budget = 0;
  bool replayed = false;
  const EvaluationRecord* best = nullptr;  // best so far (this one included)
  double seconds_per_evaluation = 0.0;     // mean of this session's new ones
  double eta_seconds = 0.0;                // at that rate, for the budget left
};

struct SearchCallbacks {
  std::function<void(const EvaluationRecord&, const SearchProgress&)>
      on_evaluation;
  std::function<bool()> stop_requested;  // checked before each evaluation
};

struct SearchResult {
  std::vector<EvaluationRecord> evaluations;  // in order
  int best = -1;                              // index into evaluations
  // max_evaluations, max_time, xtol_rel, ftol_rel, interrupted, or
  // "nlopt: <result>"; one entry per local search in `per_start`.
  std::string stop_reason;
  std::vector<std::string> per_start;
  bool interrupted = false;
  long long replayed = 0;
  double evaluation_seconds = 0.0;  // sum over the evaluations (recorded)
};

// Runs the search. Exceptions from `evaluate` propagate after NLopt has
// returned; JournalMismatch when the journal's search evaluations are not
// the ones this search asks for (other points, or more of them).
SearchResult RunSearch(const ParameterSpace& space,
                       const SearchOptions& options, const Evaluator& evaluate,
                       EvaluationLog& log, const SearchCallbacks& callbacks);

}  // namespace avoidlab
