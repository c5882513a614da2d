#pragma once

// What avoidlab needs to fly the estimator: its name, description, options
// section, factory and memory.

#include <avoidlab/estimators/estimator_registry.h>

namespace pseudo_linear {

avoidlab::EstimatorRegistration PseudoLinearRegistration();

}  // namespace pseudo_linear
