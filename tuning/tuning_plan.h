#pragma once

// Everything `avoidlab tune` checks before any simulation runs: the
// parameter space, the objective, the NLopt algorithm and its options, the
// search-only settings, the racing stages and the held-out validation set. A
// failure here is bad input (exit status 2) and its message names the key.

#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"
#include "avoidlab/tuning/objective.h"
#include "avoidlab/tuning/parameter_space.h"
#include "avoidlab/tuning/race.h"
#include "avoidlab/tuning/search.h"
#include "avoidlab/tuning/tuning_scenario.h"

namespace avoidlab {

struct TuningPlan {
  Config config;         // the resolved config: baseline, validation, report
  Config search_config;  // config + tuning.search_settings: the search
  ParameterSpace space;
  Objective objective;
  SearchOptions search;
  RacePlan race;  // tuning.stages; off when empty
  // The training scenarios, then the transfer ones; one (the config
  // itself, unnamed) without tuning.scenarios and tuning.transfer.
  std::vector<TuningScenario> scenarios;
  // Named scenarios (tuning.scenarios or tuning.transfer given): the
  // journal, the validation directories and the report name each one.
  bool family() const {
    return !scenarios.empty() && !scenarios[0].name.empty();
  }
  int training_scenarios() const;
};

Status PlanTuning(const Config& config, TuningPlan& plan);

}  // namespace avoidlab
