#pragma once

// Classical fourth-order Runge-Kutta on the joint 12-dimensional (x, P)
// system of eq 22-23, with a fixed number of sub-steps per interval.

#include "estimators/spherical_propagator.h"

namespace avoidlab {

class Rk4Propagator final : public SphericalPropagator {
 public:
  explicit Rk4Propagator(int substeps = 1) : substeps_(substeps) {}
  Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q_c,
                   Eigen::Vector3d& x, Eigen::Matrix3d& P) override;

 private:
  int substeps_;
};

}  // namespace avoidlab
