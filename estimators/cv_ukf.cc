#include "avoidlab/estimators/cv_ukf.h"

#include <Eigen/Cholesky>
#include <array>

#include "avoidlab/estimators/estimator_checks.h"

namespace avoidlab {
namespace {

constexpr std::array<bool, 6> kCartesianState = {false, false, false,
                                                 false, false, false};
constexpr std::array<bool, 2> kBearingPair = {true, false};  // azimuth wraps

}  // namespace

Status CvUkf::Correct(const UavState& uav, const Bearing& z, double range,
                      Vector6& x, Matrix6& P) {
  SigmaSet<kStates, kPoints> points;
  if (!DrawSigmaPoints(x, P, weights_, points)) {
    return NotPositiveDefinite(name(), "covariance before update");
  }
  SigmaSet<2, kPoints> bearings;
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector3d d = points.col(i).head<3>() - uav.position;
    if (!(d.head<2>().norm() > 0.0)) {
      return Status::Error(FailureCode::kInvalidState,
                           "cv_ukf: a sigma point's line of sight is "
                           "vertical, azimuth undefined");
    }
    bearings.col(i) = bearing().Predict(d);  // eq 6b-6c
  }
  const Eigen::Vector2d predicted =
      AngleAwareMean<2>(bearings, weights_, kBearingPair);
  const Eigen::Matrix2d S =
      CrossCovariance<2, 2>(bearings, predicted, kBearingPair, bearings,
                            predicted, kBearingPair, weights_) +
      bearing().Covariance(range);
  const Eigen::Matrix<double, 6, 2> P_xz = CrossCovariance<6, 2>(
      points, x, kCartesianState, bearings, predicted, kBearingPair, weights_);
  const Eigen::Vector2d nu = BearingModel::Innovation(z, predicted);
  innovation_ = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(name(), "innovation covariance");
  }
  const Eigen::Matrix<double, 6, 2> K =
      S_llt.solve(P_xz.transpose()).transpose();
  const Matrix6 P_new = P - K * S * K.transpose();
  x = x + K * nu;
  P = 0.5 * (P_new + P_new.transpose());
  return Status::Ok();
}

}  // namespace avoidlab
