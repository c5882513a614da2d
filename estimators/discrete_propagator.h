#pragma once

// A discrete (one-step) propagator of eq 22-23 for comparison studies:
// the state by the exact relative motion over the interval (the object is
// static and the UAV's acceleration constant, so X_r(t) = X_r0 - X(t) +
// X(0) exactly, eq 1-2), the covariance by P = Phi P Phi^T + Q_d with A of
// eq 23 frozen at the interval's midpoint.
//   kVanLoan:    Phi = expm(A dt), Q_d = int_0^dt e^{As} Q e^{A^T s} ds,
//                both from one 6x6 exponential (Van Loan 1978).
//   kFirstOrder: Phi = I + A dt, Q_d = Q dt.
// The EKF's discrete Q interpretation passes Q_c = 0 and adds Q after.

#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/estimators/relative_propagator.h"

namespace avoidlab {

enum class DiscreteScheme { kVanLoan = 0, kFirstOrder = 1 };

class DiscretePropagator final : public RelativePropagator {
 public:
  explicit DiscretePropagator(
      DiscreteScheme scheme = DiscreteScheme::kVanLoan,
      RelativeCoordinates coordinates = RelativeCoordinates::kSpherical)
      : scheme_(scheme), coordinates_(coordinates) {}
  Status Propagate(const UavMotion& motion, const Eigen::Matrix3d& Q_c,
                   Eigen::Vector3d& x, Eigen::Matrix3d& P) override;

 private:
  DiscreteScheme scheme_;
  RelativeCoordinates coordinates_;
};

}  // namespace avoidlab
