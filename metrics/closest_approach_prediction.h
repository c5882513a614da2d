#pragma once

// The closest point of approach (CPA) predicted from a relative state, the
// quantity avoidance acts on: with the object at r = p - X and moving at
// w = v - V relative to the UAV, both on straight lines from now, the
// closest approach comes t* = max(0, -r.w / |w|^2) from now, at the miss
// distance |r + w t*| (t* = 0 when they do not close, or w = 0). The
// metrics compare the prediction from a track's estimate with the one
// from the truth at the same moment, and weigh the miss-distance error by
// its variance under the track's own 6x6 covariance of [p; v] (the
// gradient by central differences).

#include <Eigen/Core>

namespace avoidlab {

struct CpaPrediction {
  double miss = 0.0;  // [m]
  double time = 0.0;  // from now [s]
};

CpaPrediction PredictCpa(const Eigen::Vector3d& relative_position,
                         const Eigen::Vector3d& relative_velocity);

// The variance of the predicted miss distance under the covariance `P` of
// the object's [p; v] (the UAV known), to first order; NaN when P is not
// finite.
double PredictedMissVariance(const Eigen::Vector3d& relative_position,
                             const Eigen::Vector3d& relative_velocity,
                             const Eigen::Matrix<double, 6, 6>& P);

}  // namespace avoidlab
