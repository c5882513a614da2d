#pragma once

// The scenarios of a tuning study (docs/tuning.md, Scenario families). With
// no tuning.scenarios the config itself is the one training scenario. With
// them, each overlay applied to the config is one training scenario: a
// candidate flies the training runs of every one, and the objective is the
// weighted sum of the scenarios' objectives. tuning.transfer names
// held-out scenarios, validated on but never searched on. A scenario
// changes the world (obstacles, camera, guidance, vehicle); it keeps the
// runs, the estimator under test and the study's settings.

#include <string>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"
#include "avoidlab/tuning/objective.h"
#include "avoidlab/tuning/parameter_space.h"

namespace avoidlab {

struct TuningScenario {
  std::string name;     // the overlay's file stem; "" for the config alone
  std::string overlay;  // the path as written; "" for the config alone
  double weight = 1.0;
  bool transfer = false;  // validated only
  Config config;          // the validation (and final training) config
  Config search_config;   // config + tuning.search_settings
  Objective objective;    // parsed for this scenario's obstacles
};

// `config` with tuning.search_settings applied: what the search flies. The
// settings may not set a searched parameter, monte_carlo.* or tuning.*.
Status ApplySearchSettings(const TuningOptions& tuning,
                           const ParameterSpace& space, Config& config);

// `config` and `search_config` are the study's resolved configs, `space`
// and `objective` its parameter space and objective. Fills `scenarios`:
// the training scenarios in order, then the transfer ones. Every refusal
// names its key (tuning.scenarios[1], tuning.transfer[0], ...).
Status PlanScenarios(const Config& config, const Config& search_config,
                     const ParameterSpace& space, const Objective& objective,
                     std::vector<TuningScenario>& scenarios);

}  // namespace avoidlab
