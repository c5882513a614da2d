#pragma once

// The phases of one tuning study's run, declared in order (kTuningPhases):
//   baseline     the config's values on the training runs (search settings)
//   search       the optimiser, every evaluation journaled (replayed on
//                --resume), raced against the incumbent when racing is on
//   final_train  untuned and tuned on the training runs with the config as
//                is (only with tuning.search_settings)
//   validation   untuned and tuned on the held-out runs, each scenario on
//                its own, their runs.csv written before their journal line
// TuningStudy::Run (tuning_study.h) runs them in order and writes the
// outputs; a tuned comparison gets them through its per-variant studies.
// After Ctrl-C the phases after the search run only what the journal
// already holds.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/record/run_record.h"
#include "avoidlab/study/study_directory.h"
#include "avoidlab/tuning/candidate.h"
#include "avoidlab/tuning/race.h"
#include "avoidlab/tuning/search.h"
#include "avoidlab/tuning/tuning_report.h"

namespace avoidlab {

struct TuneCallbacks;

class TuningRun {
 public:
  // `dir` receives the validation runs; `validation_runs` keeps those this
  // process flew, by folder below validation/.
  TuningRun(const TuningPlan& plan, const TuneCallbacks& callbacks,
            EvaluationLog& log, StudyDirectory& dir, int threads,
            std::map<std::string, std::vector<EpisodeResult>>& validation_runs);

  Status Baseline();
  Status Search();
  Status FinalTrain();
  Status Validation();

  TuningResults& results() { return results_; }

 private:
  // One Monte Carlo batch of the scenarios at a point on (seed, runs).
  // `validation_dir`: keep the per-run success flags and write the runs to
  // validation/<validation_dir>/runs.csv (one scenario). `raced`: fly it in
  // the race's stages against the incumbent.
  Evaluator MakeEvaluator(const std::vector<CandidateScenario>& scenarios,
                          long long seed, long long runs,
                          const std::string& label,
                          const std::string& validation_dir,
                          bool raced = false);
  // The training scenarios, with the search settings or the config as is.
  std::vector<CandidateScenario> Training(bool search_settings) const;
  // An evaluation after the search; after Ctrl-C only one the journal
  // already holds.
  std::optional<EvaluationRecord> Fixed(const std::string& phase,
                                        const std::string& label,
                                        const std::vector<double>& x,
                                        const Evaluator& evaluate);
  void Say(const std::string& message) const;

  const TuningPlan& plan_;
  const TuneCallbacks& callbacks_;
  EvaluationLog& log_;
  StudyDirectory& dir_;
  int threads_;
  std::map<std::string, std::vector<EpisodeResult>>& validation_runs_;
  // The best candidate flown on every training run so far (racing).
  Incumbent incumbent_;
  std::vector<double> start_;
  TuningResults results_;
};

struct TuningPhase {
  const char* name;
  Status (TuningRun::*run)();
};
inline constexpr TuningPhase kTuningPhases[] = {
    {"baseline", &TuningRun::Baseline},
    {"search", &TuningRun::Search},
    {"final_train", &TuningRun::FinalTrain},
    {"validation", &TuningRun::Validation}};

}  // namespace avoidlab
