#pragma once

// The closest point of approach (CPA) predicted from a relative state
// (PredictCpa, episode/geometry.h). The metrics compare the prediction from a
// track's estimate with the one from the truth at the same moment, and weigh
// the miss-distance error by its variance under the track's own 6x6 covariance
// of [p; v] (the gradient by central differences).

#include <Eigen/Core>

#include "avoidlab/episode/geometry.h"

namespace avoidlab {

// The variance of the predicted miss distance under the covariance `P` of
// the object's [p; v] (the UAV known), to first order; NaN when P is not
// finite.
double PredictedMissVariance(const Eigen::Vector3d& relative_position,
                             const Eigen::Vector3d& relative_velocity,
                             const Eigen::Matrix<double, 6, 6>& P);

}  // namespace avoidlab
