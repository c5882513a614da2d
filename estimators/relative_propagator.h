#pragma once

// Propagator seam of the bearing-aligned EKFs (spherical and inverse
// depth): carries (x, P) over one interval by x' = f(x) (eq 22) and
// P' = A P + P A^T + Q (eq 23), in the coordinates the propagator was made
// for (relative_coordinates.h). RK4, CVODE and a discrete step plug in
// behind the same interface.

#include <Eigen/Core>

#include "avoidlab/common/status.h"
#include "avoidlab/estimators/estimator.h"

namespace avoidlab {

class RelativePropagator {
 public:
  virtual ~RelativePropagator() = default;
  // Q_c is the continuous-time spectral density used in eq 23 over the
  // interval; the relative velocity is -motion.VelocityAt(tau).
  virtual Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q_c,
                           Eigen::Vector3d& x, Eigen::Matrix3d& P) = 0;
};

}  // namespace avoidlab
