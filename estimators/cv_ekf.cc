#include "avoidlab/estimators/cv_ekf.h"

#include <Eigen/Cholesky>

#include "avoidlab/estimators/estimator_checks.h"

namespace avoidlab {

Status CvEkf::Correct(const UavState& uav, const Bearing& z, double range,
                      Vector6& x, Matrix6& P) {
  const Eigen::Vector3d d = x.head<3>() - uav.position;
  // H = [d(theta, phi)/dp, 0]: the bearing sees the position only.
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H.leftCols<3>() = bearing().Jacobian(d);
  const Eigen::Matrix2d R = bearing().Covariance(range);
  const Eigen::Vector2d nu =
      BearingModel::Innovation(z, bearing().Predict(d));  // eq 25
  const Eigen::Matrix<double, 2, 6> HP = H * P;
  const Eigen::Matrix2d S = HP * H.transpose() + R;
  innovation_ = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(name(), "innovation covariance");
  }
  const Eigen::Matrix<double, 6, 2> K = S_llt.solve(HP).transpose();  // eq 24
  const Matrix6 I_KH = Matrix6::Identity() - K * H;  // eq 26, Joseph form
  Matrix6 P_new = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  x = x + K * nu;
  P = 0.5 * (P_new + P_new.transpose());
  return Status::Ok();
}

}  // namespace avoidlab
