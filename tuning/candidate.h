#pragma once

// One objective evaluation of a tuning study: the plan's parameters set to a
// candidate point in a copy of a config, one Monte Carlo batch of runs
// (seed, 0..runs-1) on the thread pool, the objective and its terms, and
// what the journal keeps about the batch (runs, failures by reason, band
// counts; with `keep_flags` the per-run success of every band, for the
// paired test). "runs" in the details is the number of runs flown. Common
// random numbers: every candidate of a study sees the same runs, so the value
// is a deterministic function of the point, the same on any number of threads.

#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/record/run_record.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/tuning/race.h"
#include "avoidlab/tuning/search.h"
#include "avoidlab/tuning/tuning_plan.h"

namespace avoidlab {

struct CandidateRuns {
  long long seed = 1;
  long long runs = 1;
  int threads = 0;  // 0 = all cores
  bool keep_flags = false;
  // details["run_losses"]: the per-run losses of a candidate flown on every
  // run (the incumbent of a race, the paired tests of validations, the
  // study database).
  bool keep_losses = false;
  // Racing (race.h): with a plan and an incumbent, the candidate is flown
  // in the plan's stages and may stop early (details["race"] says where
  // and why).
  const RacePlan* race = nullptr;
  const Incumbent* incumbent = nullptr;
};

// Keys in an evaluation's details: "band_successes" holds, under "all" and
// under ObstacleKey(i), the successes of bands S-1..S-5; "success_flags"
// holds one '0'/'1' string per run under BandKey(b) (all obstacles).
inline std::string BandKey(int band) { return "S-" + std::to_string(band); }
inline std::string ObstacleKey(int obstacle) {  // 1-based
  return "ob" + std::to_string(obstacle);
}

// One scenario a candidate flies: the config it sets the point in, the
// objective of its runs and the scenario's weight. `name` is empty for the
// config alone.
struct CandidateScenario {
  const Config* base = nullptr;
  const Objective* objective = nullptr;
  double weight = 1.0;
  std::string name;
};

// The candidate on the same runs of every scenario. Its objective is the
// weighted sum of the scenarios' objectives, each term the weighted sum of
// that term's losses, and a run's loss the weighted sum of run i's losses
// (racing pairs those). With named scenarios details["scenarios"][name]
// holds each one's details and details["runs"] the runs flown in each.
// A point some scenario cannot take (cross-field validation) scores the
// worst value, with the reason in details["invalid"]. `results` (for one
// scenario) receives its runs.
Evaluation EvaluateCandidate(const TuningPlan& plan,
                             const std::vector<CandidateScenario>& scenarios,
                             const std::vector<double>& physical,
                             const CandidateRuns& runs,
                             const MonteCarloCallbacks& callbacks = {},
                             std::vector<EpisodeResult>* results = nullptr);
// The one scenario `base` with the plan's objective.
Evaluation EvaluateCandidate(const TuningPlan& plan, const Config& base,
                             const std::vector<double>& physical,
                             const CandidateRuns& runs,
                             const MonteCarloCallbacks& callbacks = {},
                             std::vector<EpisodeResult>* results = nullptr);

}  // namespace avoidlab
