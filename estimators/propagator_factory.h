#pragma once

#include <memory>

#include "estimators/estimator_options.h"
#include "estimators/relative_coordinates.h"
#include "estimators/relative_propagator.h"

namespace avoidlab {

// The propagator selected by options.propagator for an EKF in
// `coordinates`; one instance per track (it may own integrator state that
// is re-used).
std::unique_ptr<RelativePropagator> MakeRelativePropagator(
    const EstimatorOptions& options,
    RelativeCoordinates coordinates = RelativeCoordinates::kSpherical);

}  // namespace avoidlab
