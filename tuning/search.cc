#include "avoidlab/tuning/search.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "avoidlab/tuning/halton.h"

namespace avoidlab {

Clock SteadyClock() {
  return [] {
    return std::chrono::duration<double>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
}

EvaluationLog::EvaluationLog(Journal* journal,
                             std::vector<EvaluationRecord> recorded,
                             Clock clock)
    : journal_(journal),
      recorded_(std::move(recorded)),
      clock_(std::move(clock)) {
  for (std::size_t i = 0; i < recorded_.size(); ++i) {
    if (recorded_[i].phase == "search") search_order_.push_back(i);
  }
}

long long EvaluationLog::pending_search() const {
  return static_cast<long long>(search_order_.size() - next_search_);
}

EvaluationRecord EvaluationLog::Evaluate(EvaluationRecord record,
                                         const Evaluator& evaluate) {
  const double t0 = clock_();
  Evaluation e = evaluate(record.physical);
  record.wall_seconds = clock_() - t0;
  record.objective = e.objective;
  record.terms = std::move(e.terms);
  record.details = std::move(e.details);
  record.cpu_us_per_track_step = e.cpu_us_per_track_step;
  if (journal_) {
    if (Status s = journal_->Append(record); !s.ok()) {
      throw std::runtime_error(s.reason());
    }
  }
  return record;
}

bool EvaluationLog::HasFixed(const std::string& phase, const std::string& label,
                             const std::vector<double>& physical) const {
  return std::any_of(
      recorded_.begin(), recorded_.end(), [&](const EvaluationRecord& r) {
        return r.phase == phase && r.label == label && r.physical == physical;
      });
}

EvaluationRecord EvaluationLog::Fixed(const std::string& phase,
                                      const std::string& label,
                                      const std::vector<double>& physical,
                                      const Evaluator& evaluate) {
  // A record of the same evaluation at another point is from an earlier
  // completion of a search that has since been extended: kept, not used.
  for (const EvaluationRecord& r : recorded_) {
    if (r.phase == phase && r.label == label && r.physical == physical) {
      return r;
    }
  }
  EvaluationRecord record;
  record.phase = phase;
  record.label = label;
  record.physical = physical;
  return Evaluate(std::move(record), evaluate);
}

EvaluationRecord EvaluationLog::Search(long long index, int start,
                                       const std::vector<double>& unit,
                                       const std::vector<double>& physical,
                                       const Evaluator& evaluate,
                                       bool& replayed) {
  if (next_search_ < search_order_.size()) {
    const EvaluationRecord& r = recorded_[search_order_[next_search_]];
    if (r.index != index || r.start != start || r.unit != unit ||
        r.physical != physical) {
      throw JournalMismatch(fmt::format(
          "search evaluation {} asks for another point than the journal "
          "holds (a journal from another build, config or algorithm?)",
          index));
    }
    ++next_search_;
    replayed = true;
    return r;
  }
  replayed = false;
  EvaluationRecord record;
  record.phase = "search";
  record.index = index;
  record.start = start;
  record.unit = unit;
  record.physical = physical;
  return Evaluate(std::move(record), evaluate);
}

namespace {

std::string StopReasonOf(const std::string& nlopt_result) {
  if (nlopt_result == "MAXEVAL_REACHED") return "max_evaluations";
  if (nlopt_result == "XTOL_REACHED") return "xtol_rel";
  if (nlopt_result == "FTOL_REACHED") return "ftol_rel";
  if (nlopt_result == "SUCCESS") return "converged (NLopt SUCCESS)";
  return "nlopt: " + nlopt_result;
}

}  // namespace

Status CheckSearchOptions(SearchOptions& options, int n) {
  const NloptSettings& s = options.nlopt;
  if (s.algorithm != kTpeAlgorithm) {
    return CheckNloptSettings(s, n, options.kind);
  }
  options.kind = AlgorithmKind::kGlobal;
  if (!s.local_algorithm.empty()) {
    return Status::Error(fmt::format(
        "tuning.local_algorithm = \"{}\": TPE uses no local optimiser; "
        "leave it empty",
        s.local_algorithm));
  }
  return Status::Ok();
}

SearchResult RunSearch(const ParameterSpace& space,
                       const SearchOptions& options, const Evaluator& evaluate,
                       EvaluationLog& log, const SearchCallbacks& callbacks) {
  SearchResult result;
  const long long budget = options.nlopt.max_evaluations;
  const int n = space.size();
  const int starts = options.kind == AlgorithmKind::kLocal ? options.starts : 1;
  long long new_count = 0;
  double new_seconds = 0.0;
  std::string own_stop;  // a stop decided here (budget, time, interrupt)

  for (int s = 0; s < starts && own_stop.empty(); ++s) {
    const long long used = static_cast<long long>(result.evaluations.size());
    const long long share = (budget - used) / (starts - s);
    if (share <= 0) break;
    std::vector<double> x0 = s == 0 ? space.StartUnit() : HaltonPoint(s, n);
    NloptSettings settings = options.nlopt;
    settings.max_evaluations = share;
    settings.random_seed =
        options.nlopt.random_seed + static_cast<unsigned long>(s);

    const long long first = used;
    bool share_used = false;
    const UnitBoxFunction f = [&](const std::vector<double>& unit, bool& stop) {
      const long long index =
          static_cast<long long>(result.evaluations.size()) + 1;
      // NLopt's own count can overrun maxeval (DIRECT finishes a sweep).
      if (index - first > share) {
        share_used = true;
        stop = true;
        return HUGE_VAL;
      }
      const bool replay_next = log.pending_search() > 0;
      if (!replay_next) {
        if (callbacks.stop_requested && callbacks.stop_requested()) {
          own_stop = "interrupted";
        } else if (options.max_time > 0.0 &&
                   result.evaluation_seconds >= options.max_time) {
          own_stop = "max_time";
        }
        if (!own_stop.empty()) {
          stop = true;
          return HUGE_VAL;
        }
      }
      bool replayed = false;
      EvaluationRecord record = log.Search(
          index, s, unit, space.ToPhysical(unit), evaluate, replayed);
      result.evaluation_seconds += record.wall_seconds;
      if (replayed) {
        ++result.replayed;
      } else {
        ++new_count;
        new_seconds += record.wall_seconds;
      }
      result.evaluations.push_back(std::move(record));
      const EvaluationRecord& last = result.evaluations.back();
      if (result.best < 0 ||
          last.objective <
              result.evaluations[static_cast<std::size_t>(result.best)]
                  .objective) {
        result.best = static_cast<int>(result.evaluations.size()) - 1;
      }
      if (callbacks.on_evaluation) {
        SearchProgress p;
        p.evaluation = index;
        p.budget = budget;
        p.replayed = replayed;
        p.best = &result.evaluations[static_cast<std::size_t>(result.best)];
        p.seconds_per_evaluation = new_count ? new_seconds / new_count : 0.0;
        p.eta_seconds =
            p.seconds_per_evaluation * static_cast<double>(budget - index);
        if (options.max_time > 0.0) {
          p.eta_seconds = std::min(
              p.eta_seconds,
              std::max(0.0, options.max_time - result.evaluation_seconds));
        }
        callbacks.on_evaluation(last, p);
      }
      return last.objective;
    };
    std::string algorithm_result = "MAXEVAL_REACHED";
    if (settings.algorithm == kTpeAlgorithm) {
      MinimiseByTpe(options.tpe, share, settings.random_seed, x0, f);
    } else {
      algorithm_result = MinimiseInUnitBox(settings, x0, f).result;
    }
    result.per_start.push_back(!own_stop.empty() ? own_stop
                               : share_used      ? "max_evaluations"
                                            : StopReasonOf(algorithm_result));
  }
  if (log.pending_search() > 0 && own_stop.empty()) {
    throw JournalMismatch(fmt::format(
        "the search ended after {} evaluations but the journal holds {} more "
        "(a journal from another build, config or algorithm?)",
        result.evaluations.size(), log.pending_search()));
  }
  result.interrupted = own_stop == "interrupted";
  if (!own_stop.empty()) {
    result.stop_reason = own_stop;
  } else if (static_cast<long long>(result.evaluations.size()) >= budget) {
    result.stop_reason = "max_evaluations";
  } else if (!result.per_start.empty()) {
    result.stop_reason = result.per_start.back();
    if (starts > 1) {
      result.stop_reason +=
          fmt::format(" (all {} local searches ended)", starts);
    }
  }
  return result;
}

}  // namespace avoidlab
