#include "avoidlab/metrics/cramer_rao.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>

#include "avoidlab/common/not_a_number.h"
#include "avoidlab/estimators/bearing_jacobian.h"

namespace avoidlab {
void BearingFisherInformation::Reset() {
  information_.setZero();
  bearings_ = 0;
}

bool BearingFisherInformation::AddPrior(const Eigen::Matrix3d& prior) {
  if (!prior.allFinite()) return false;
  const double scale = prior.cwiseAbs().maxCoeff();
  if (!(scale > 0.0) ||
      (prior - prior.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale) {
    return false;
  }
  const Eigen::Matrix3d symmetric = 0.5 * (prior + prior.transpose());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(symmetric);
  if (eigen.info() != Eigen::Success) return false;
  const Eigen::Vector3d& variances = eigen.eigenvalues();  // ascending
  if (!(variances(0) > kMinReciprocalCondition * variances(2))) return false;
  // P0^-1 = V diag(1/lambda) V^T, symmetric by construction.
  information_ += eigen.eigenvectors() * variances.cwiseInverse().asDiagonal() *
                  eigen.eigenvectors().transpose();
  return true;
}

void BearingFisherInformation::AddRangePrior(const Eigen::Vector3d& relative,
                                             double sigma) {
  const double norm = relative.norm();
  if (!(sigma > 0.0) || !std::isfinite(sigma) || !(norm > 0.0) ||
      !std::isfinite(norm)) {
    return;
  }
  const Eigen::Vector3d u = relative / norm;
  information_.noalias() += u * u.transpose() / (sigma * sigma);
}

void BearingFisherInformation::AddBearing(const Eigen::Vector3d& relative,
                                          double sigma, double log_slope) {
  if (!(sigma > 0.0) || !std::isfinite(sigma) || !relative.allFinite()) return;
  if (relative.x() == 0.0 && relative.y() == 0.0) return;
  const Eigen::Matrix<double, 2, 3> H = BearingJacobian<double>(relative);
  // H^T R^-1 H with R = sigma^2 I_2 (eq 16-17).
  information_.noalias() += H.transpose() * H / (sigma * sigma);
  // R = sigma(r)^2 I_2: 1/2 tr(R^-1 dR R^-1 dR) = 4 (d log sigma)^2 along
  // the line of sight.
  if (log_slope != 0.0 && std::isfinite(log_slope)) {
    const Eigen::Vector3d u = relative.normalized();
    information_.noalias() += 4.0 * log_slope * log_slope * u * u.transpose();
  }
  ++bearings_;
}

std::optional<Eigen::Matrix3d> BearingFisherInformation::Invert(
    const Eigen::Matrix3d& J) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(J);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d& lambda = eigen.eigenvalues();  // ascending
  if (!(lambda(2) > 0.0) ||
      !(lambda(0) > kMinReciprocalCondition * lambda(2))) {
    return std::nullopt;
  }
  return Eigen::Matrix3d(eigen.eigenvectors() *
                         lambda.cwiseInverse().asDiagonal() *
                         eigen.eigenvectors().transpose());
}

double BearingFisherInformation::RootTraceBound() const {
  const std::optional<Eigen::Matrix3d> bound = Bound();
  return bound ? std::sqrt(bound->trace()) : kNaN;
}

double BearingFisherInformation::RangeSigmaBound(
    const Eigen::Vector3d& relative) const {
  const double norm = relative.norm();
  if (!(norm > 0.0) || !std::isfinite(norm)) return kNaN;
  const std::optional<Eigen::Matrix3d> bound = Bound();
  if (!bound) return kNaN;
  const Eigen::Vector3d u = relative / norm;
  return std::sqrt(u.dot(*bound * u));
}

double RangeGuessSigma(double range, double range_guess_error) {
  return range_guess_error * range / std::sqrt(3.0);
}

}  // namespace avoidlab
