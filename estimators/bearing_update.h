#pragma once

// The measurement update of one bearing on a Gaussian state, apart from
// the state's meaning (docs/estimators.md, Models apart from filters): the
// linearised (EKF) update on a state whose first three components are the
// object's position, and the unscented update from sigma points whose
// bearings the filter has predicted. Every Gaussian filter's update is one
// of the two with the bearing model's R: the Cartesian EKF and cv_ekf the
// first, the UKFs and cv_ukf the second, for N = 3 or 6 states. Fixed-size
// throughout: nothing here allocates.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/unscented_transform.h"

namespace avoidlab {

// The EKF update of (x, P) with the bearing z of d = X_ob - X, the
// position block of x seen through d (H = [d(theta, phi)/dd, 0]; the
// caller checks that d is not vertical), R at `range`: K = P H^T S^-1 with
// S = H P H^T + R (eq 24), x + K nu (eq 25), the Joseph form of eq 26.
// Sets `innovation` (applied false). Fails, leaving x and P, when S is not
// positive definite.
template <int N>
Status KalmanBearingUpdate(std::string_view filter, const BearingModel& model,
                           const Eigen::Vector3d& d, double range,
                           const Bearing& z, Eigen::Matrix<double, N, 1>& x,
                           Eigen::Matrix<double, N, N>& P,
                           Innovation& innovation) {
  using Matrix = Eigen::Matrix<double, N, N>;
  Eigen::Matrix<double, 2, N> H = Eigen::Matrix<double, 2, N>::Zero();
  H.template leftCols<3>() = model.Jacobian(d);
  const Eigen::Matrix2d R = model.Covariance(range);  // eq 28
  const Eigen::Vector2d nu = BearingModel::Innovation(z, model.Predict(d));
  // As S and P are symmetric, K^T = S^-1 (H P).
  const Eigen::Matrix<double, 2, N> HP = H * P;
  const Eigen::Matrix2d S = HP * H.transpose() + R;
  innovation = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(filter, "innovation covariance");
  }
  const Eigen::Matrix<double, N, 2> K = S_llt.solve(HP).transpose();
  const Matrix I_KH = Matrix::Identity() - K * H;
  const Matrix P_new = I_KH * P * I_KH.transpose() + K * R * K.transpose();
  x = x + K * nu;
  P = 0.5 * (P_new + P_new.transpose());
  return Status::Ok();
}

// The unscented update of (x, P) with the bearing z, from the sigma points
// `points` of (x, P) (angles: which state components are angles) and the
// bearing the filter predicts for each, `bearings`, with R added to their
// spread. Sets `innovation` (applied false). Fails, leaving x and P, when
// S is not positive definite.
template <int N, int Points>
Status UnscentedBearingUpdate(
    std::string_view filter, const SigmaSet<N, Points>& points,
    const SigmaSet<2, Points>& bearings, const std::array<bool, N>& angles,
    const UnscentedWeights& weights, const Eigen::Matrix2d& R, const Bearing& z,
    Eigen::Matrix<double, N, 1>& x, Eigen::Matrix<double, N, N>& P,
    Innovation& innovation) {
  constexpr std::array<bool, 2> kBearingPair = {true, false};  // az wraps
  const Eigen::Vector2d predicted =
      AngleAwareMean<2>(bearings, weights, kBearingPair);
  const Eigen::Matrix2d S =
      CrossCovariance<2, 2>(bearings, predicted, kBearingPair, bearings,
                            predicted, kBearingPair, weights) +
      R;
  const Eigen::Matrix<double, N, 2> P_xz = CrossCovariance<N, 2>(
      points, x, angles, bearings, predicted, kBearingPair, weights);
  const Eigen::Vector2d nu = BearingModel::Innovation(z, predicted);
  innovation = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(filter, "innovation covariance");
  }
  // K = P_xz S^-1; S symmetric, so K^T = S^-1 P_xz^T.
  const Eigen::Matrix<double, N, 2> K =
      S_llt.solve(P_xz.transpose()).transpose();
  const Eigen::Matrix<double, N, N> P_new = P - K * S * K.transpose();
  x = x + K * nu;
  P = 0.5 * (P_new + P_new.transpose());
  return Status::Ok();
}

}  // namespace avoidlab
