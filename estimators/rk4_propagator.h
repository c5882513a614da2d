#pragma once

// Classical fourth-order Runge-Kutta on the joint 12-dimensional (x, P)
// system of eq 22-23, with a fixed number of sub-steps per interval.

#include "estimators/relative_coordinates.h"
#include "estimators/relative_propagator.h"

namespace avoidlab {

class Rk4Propagator final : public RelativePropagator {
 public:
  explicit Rk4Propagator(int substeps = 1, RelativeCoordinates coordinates =
                                               RelativeCoordinates::kSpherical)
      : substeps_(substeps), coordinates_(coordinates) {}
  Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q_c,
                   Eigen::Vector3d& x, Eigen::Matrix3d& P) override;

 private:
  int substeps_;
  RelativeCoordinates coordinates_;
};

}  // namespace avoidlab
