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
  // run (for the incumbent of a race and for paired tests of validations).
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

// A point the config cannot take (cross-field validation) scores the
// objective's worst value, with the reason in details["invalid"].
Evaluation EvaluateCandidate(const TuningPlan& plan, const Config& base,
                             const std::vector<double>& physical,
                             const CandidateRuns& runs,
                             const MonteCarloCallbacks& callbacks = {},
                             std::vector<EpisodeResult>* results = nullptr);

}  // namespace avoidlab
