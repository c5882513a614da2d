#pragma once

#include <memory>

#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/estimators/relative_propagator.h"

namespace avoidlab {

// The propagator selected by options.propagator for an EKF in
// `coordinates`; one instance per track (it may own integrator state that
// is re-used).
std::unique_ptr<RelativePropagator> MakeRelativePropagator(
    const EstimatorBeliefs& options,
    RelativeCoordinates coordinates = RelativeCoordinates::kSpherical);

}  // namespace avoidlab
