#include "avoidlab/estimators/bearing_model.h"

#include "avoidlab/estimators/bearing_jacobian.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

Eigen::Vector2d BearingModel::Predict(const Eigen::Vector3d& relative) const {
  return BearingOf<double>(relative);  // eq 6b-6c
}

Eigen::Matrix<double, 2, 3> BearingModel::Jacobian(
    const Eigen::Vector3d& relative) const {
  return BearingJacobian<double>(relative);
}

double BearingModel::Sigma(double range) const {
  return noise_ == BearingNoiseModel::kConstant
             ? sigma_rad_
             : BearingNoiseSigma(range, m0_, delta_, width_of_view_rad_);
}

Eigen::Matrix2d BearingModel::Covariance(double range) const {
  const double sigma = Sigma(range);
  return Eigen::Matrix2d::Identity() * (sigma * sigma);  // eq 28
}

Eigen::Vector2d BearingModel::Innovation(const Bearing& measured,
                                         const Eigen::Vector2d& predicted) {
  return {WrapAngle(measured.azimuth - predicted(0)),
          measured.elevation - predicted(1)};
}

}  // namespace avoidlab
