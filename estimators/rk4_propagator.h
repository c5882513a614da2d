#pragma once

// Classical fourth-order Runge-Kutta on eq 22-23, with a fixed number of
// sub-steps per interval, in one of two forms for the covariance
// (estimator.rk4_covariance):
//   joint:      RK4 on the 12-dimensional (x, P) system, P' = A P + P A^T + Q;
//   transition: RK4 on (x, Phi) with Phi' = A Phi, Phi(0) = I, and on
//               the noise part S' = A S + S A^T + Q from S(0) = 0, then
//               P <- Phi P Phi^T + S: the congruence keeps P positive
//               definite; S is h Q to first order, and where it is not
//               positive semi-definite (large h |A|, metres from the
//               object) Simpson's rule on Phi Q Phi^T replaces it.
// The state x takes the same RK4 stages in both forms.

#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/estimators/relative_propagator.h"

namespace avoidlab {

class Rk4Propagator final : public RelativePropagator {
 public:
  explicit Rk4Propagator(
      int substeps = 1,
      RelativeCoordinates coordinates = RelativeCoordinates::kSpherical,
      Rk4Covariance covariance = Rk4Covariance::kJoint)
      : substeps_(substeps),
        coordinates_(coordinates),
        covariance_(covariance) {}
  Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q_c,
                   Eigen::Vector3d& x, Eigen::Matrix3d& P) override;

 private:
  // One sub-step of length h in the transition form.
  void TransitionStep(const Eigen::Vector3d& v0, const Eigen::Vector3d& v_half,
                      const Eigen::Vector3d& v1, double h,
                      const Eigen::Matrix3d& Q_c, Eigen::Vector3d& x,
                      Eigen::Matrix3d& P) const;

  int substeps_;
  RelativeCoordinates coordinates_;
  Rk4Covariance covariance_;
};

}  // namespace avoidlab
