#pragma once

// The whole resolved configuration of a study: one section per component,
// each an Options struct with documented defaults. The built-in default is
// the paper's setup (Table 2 scenario, DGG).

#include "avoidlab/association/association_options.h"
#include "avoidlab/common/fields.h"
#include "avoidlab/config/compare_options.h"
#include "avoidlab/config/metrics_options.h"
#include "avoidlab/config/sim_options.h"
#include "avoidlab/config/tuning_options.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/track.h"
#include "avoidlab/guidance/guidance.h"
#include "avoidlab/plant/camera.h"
#include "avoidlab/plant/navigation_error.h"
#include "avoidlab/plant/process_noise.h"
#include "avoidlab/plant/scenario.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

// Steps of one run (sim.time_limit / sim.dt) and the camera period are
// counted in int; this bounds both (2e4 s of flight at the 0.02 s step).
inline constexpr long long kMaxStepsPerRun = 1000000;

struct Config {
  SimOptions sim;
  ScenarioOptions scenario;
  UavOptions uav;
  CameraOptions camera;               // the world's camera
  NavigationErrorOptions navigation;  // the UAV's navigation error
  AssociationOptions association;     // detections to tracks
  ProcessNoiseOptions process_noise;  // the world's truth process noise
  EstimatorOptions estimator;         // the filter's own beliefs
  TrackOptions track;
  GuidanceOptions guidance;
  MonteCarloOptions monte_carlo;
  MetricsOptions metrics;
  TuningOptions tuning;    // read by `avoidlab tune` only
  CompareOptions compare;  // read by `avoidlab compare` only

  void DescribeFields(FieldVisitor& v);
  // Ranges of every field, then the constraints between fields. Pure: no
  // I/O, no machine state (what a config needs of the machine, its memory,
  // is the runner's preflight: study/memory_preflight.h).
  Status Validate() const;

  // Camera period in simulation steps (camera.rate_hz * sim.dt must divide).
  int CameraPeriodSteps() const;
  // camera.latency_s in steps of sim.dt (Validate: a whole number).
  int CameraLatencySteps() const;
};

}  // namespace avoidlab
