#pragma once

// The part of the conformance suite that needs nothing but the registered
// name, run at run time on any registered estimator: the Python package's
// avoidlab.testing.check_estimator calls it for estimators written in
// Python (the typed GoogleTest suite, estimator_conformance.h, adds the
// checks that need the estimator's own measurement model and Jacobians).

#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/estimators/estimator_options.h"

namespace avoidlab::testing_support {

struct ConformanceCheck {
  std::string name;
  bool passed = false;
  std::string detail;  // why it failed, or what it measured
};

// Flies estimator `name` (made through the registry with `options`):
// covariance symmetric positive definite after every step of `spd_runs`
// noisy weaving flights (1000 steps each); convergence to 1 % of the range
// with noise-free bearings and parallax (the angle Q at 1/100); the
// inertial point kept by re-initialisation; NativeOf / NativeError and the
// innovation report; a non-finite bearing refused with kNonFinite.
std::vector<ConformanceCheck> RunConformanceChecks(
    std::string_view name, const EstimatorOptions& options, int spd_runs = 5);

}  // namespace avoidlab::testing_support
