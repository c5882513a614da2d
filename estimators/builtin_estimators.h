#pragma once

// The built-in estimators' registrations, in the order of the
// avoidlab_builtin_estimator lines of estimators/CMakeLists.txt (the file
// that defines this function is generated from them). The registry adds them
// before its first look-up.

#include <vector>

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab {

std::vector<EstimatorRegistration> BuiltinEstimators();

}  // namespace avoidlab
