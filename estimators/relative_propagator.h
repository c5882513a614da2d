#pragma once

// Propagator seam of the spherical EKF: carries (x, P) over one interval by
// x' = f(x) (eq 22) and P' = A P + P A^T + Q (eq 23). RK4 now; CVODE and a
// discrete propagator plug in behind the same interface.

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "common/status.h"
#include "estimators/estimator.h"

namespace avoidlab {

class SphericalPropagator {
 public:
  virtual ~SphericalPropagator() = default;
  // Q_c is the continuous-time spectral density used in eq 23 over the
  // interval; the relative velocity is -motion.VelocityAt(tau).
  virtual Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q_c,
                           Eigen::Vector3d& x, Eigen::Matrix3d& P) = 0;
};

}  // namespace avoidlab
