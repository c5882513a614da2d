#pragma once

// The parts of the module avoidlab._avoidlab, one concept each; module.cc
// puts them together. The documented API is the avoidlab package
// (python/avoidlab/).

#include <pybind11/pybind11.h>

#include "avoidlab/common/status.h"

namespace avoidlab::python {

// A status that is not ok raises ValueError with its message (the command
// line's, which names the key and the allowed range).
inline void ThrowIfError(const Status& s) {
  if (!s.ok()) throw pybind11::value_error(s.reason());
}

// Config, tuning_space.
void BindConfig(pybind11::module_& m);
// UavState, Bearing, UavMotion, EstimatorBeliefs, register_estimator,
// estimators, conformance_checks.
void BindEstimators(pybind11::module_& m);
// StudyCore and the commands: monte_carlo, reproduce, compare, tune,
// replay, run_episode, objective_per_run; version, set_data_directory.
void BindStudies(pybind11::module_& m);

}  // namespace avoidlab::python
