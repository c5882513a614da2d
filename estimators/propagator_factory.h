#pragma once

#include <memory>

#include "estimators/estimator_options.h"
#include "estimators/spherical_propagator.h"

namespace avoidlab {

// The spherical EKF's propagator selected by options.propagator; one
// instance per track (it may own integrator state that is re-used).
std::unique_ptr<SphericalPropagator> MakeSphericalPropagator(
    const EstimatorOptions& options);

}  // namespace avoidlab
