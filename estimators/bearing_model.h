#pragma once

// The filter's bearing model, apart from any filter (docs/estimators.md,
// Models apart from filters): the predicted bearing of a relative vector
// d = X_ob - X (eq 6b-6c), its Jacobian with respect to d (and so to the
// object's inertial position), and the filter's own belief of the noise:
// R = sigma^2 I_2 with sigma of eq 16-17 at the filter's range estimate
// (range_dependent: m0, delta, w_v) or a constant sigma (constant).

#include <Eigen/Core>

#include "avoidlab/plant/camera.h"

namespace avoidlab {

class BearingModel {
 public:
  // sigma_rad is read when noise is kConstant; m0 [%], delta and w_v [rad]
  // when kRangeDependent.
  BearingModel(BearingNoiseModel noise, double m0, double delta,
               double width_of_view_rad, double sigma_rad)
      : noise_(noise),
        m0_(m0),
        delta_(delta),
        width_of_view_rad_(width_of_view_rad),
        sigma_rad_(sigma_rad) {}

  // The paper's model (eq 16-17, 28), the still-object filters' own.
  static BearingModel RangeDependent(double m0, double delta,
                                     double width_of_view_rad) {
    return BearingModel(BearingNoiseModel::kRangeDependent, m0, delta,
                        width_of_view_rad, 0.0);
  }

  Eigen::Vector2d Predict(const Eigen::Vector3d& relative) const;
  // d(theta, phi)/d(relative); the caller checks that the line of sight is
  // not vertical.
  Eigen::Matrix<double, 2, 3> Jacobian(const Eigen::Vector3d& relative) const;
  // The std of each angle at the filter's range estimate [rad].
  double Sigma(double range) const;
  // R = Sigma(range)^2 I_2 [rad^2] (eq 28).
  Eigen::Matrix2d Covariance(double range) const;
  // The measured minus the predicted bearing, azimuth wrapped.
  static Eigen::Vector2d Innovation(const Bearing& measured,
                                    const Eigen::Vector2d& predicted);

 private:
  BearingNoiseModel noise_;
  double m0_, delta_, width_of_view_rad_, sigma_rad_;
};

}  // namespace avoidlab
