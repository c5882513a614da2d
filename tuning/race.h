#pragma once

// Racing on common random numbers (docs/tuning.md, Racing). A candidate is
// flown in stages, on the first stages[0] training runs, then up to
// stages[1], and so on, always the same runs in the same order. After each
// stage but the last, its per-run losses are compared, paired, with the
// incumbent's on the same runs (the incumbent is the best candidate flown
// on every training run so far; the first is the baseline). A candidate
// that is worse with confidence 1 - alpha stops there.
//
// The test: the objective is a weighted sum of per-run loss terms, so it
// is the mean of per-run losses L_i, and candidate and incumbent are flown
// on the same runs; the differences d_i = L_i(candidate) - L_i(incumbent)
// are independent over runs, bounded, and their mean is close to normal
// for 100 runs or more. A one-sided paired t-test of mean(d) > 0 at level
// alpha / (stages - 1) per look (Bonferroni), so the chance that a
// candidate as good as the incumbent is stopped at some stage is at most
// alpha.
//
// A stopped candidate reports incumbent objective + mean(d): the paired
// estimate of its own objective on every run. It is above the incumbent's
// (mean(d) > 0 when it stops), so the search can never take it for the
// best, and local algorithms still see how much worse it is.

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/config/tuning_options.h"
#include "avoidlab/stats/paired_t.h"
#include "avoidlab/tuning/journal.h"
#include "avoidlab/tuning/objective.h"

namespace avoidlab {

struct RacePlan {
  std::vector<long long> stages;  // empty: no racing
  double alpha = 0.05;
  bool on() const { return !stages.empty(); }
  int looks() const { return static_cast<int>(stages.size()) - 1; }
  double AlphaPerLook() const;
};

// tuning.stages and tuning.race_alpha against the training runs and the
// objective: increasing stages, the last equal to `training_runs`, and no
// whole-batch term in the objective (those are not means of per-run
// losses). The message names the key.
Status PlanRace(const TuningOptions& tuning, long long training_runs,
                const Objective& objective, RacePlan& plan);

// The best candidate flown on every training run: its objective there and
// its per-run losses.
struct Incumbent {
  double objective = 0.0;
  std::vector<double> losses;
  bool empty() const { return losses.empty(); }
};

// `record` becomes the incumbent if it was flown on every training run
// (it has details["run_losses"]) and its objective is below the
// incumbent's (or there is none yet). Returns whether it did.
bool ConsiderForIncumbent(const EvaluationRecord& record, Incumbent& incumbent);

struct RaceLook {
  PairedTTest test;  // candidate - incumbent on the runs flown so far
  bool stop = false;
  nlohmann::json ToJson() const;
};

// The look after a stage: the candidate's first losses.size() per-run
// losses against the incumbent's.
RaceLook LookAtStage(const RacePlan& plan, const Incumbent& incumbent,
                     std::span<const double> losses);

// What a candidate stopped at `look` reports to the search.
double StoppedValue(const Incumbent& incumbent, const RaceLook& look);

// Flies runs [first, first + count) of the candidate and returns their
// per-run losses, in run order.
using FlyRuns =
    std::function<std::vector<double>(long long first, long long count)>;

struct RaceOutcome {
  std::vector<double> losses;  // of the runs flown, in run order
  std::vector<RaceLook> looks;
  std::optional<double> stopped_value;  // set when it stopped early
};

// One candidate's race: stage after stage through `fly`, a look after
// each but the last, stopped at the first look that says stop.
RaceOutcome RunRace(const RacePlan& plan, const Incumbent& incumbent,
                    const FlyRuns& fly);

}  // namespace avoidlab
