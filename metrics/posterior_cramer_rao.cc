#include "avoidlab/metrics/posterior_cramer_rao.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>

#include "avoidlab/common/not_a_number.h"
#include "avoidlab/metrics/cramer_rao.h"

namespace avoidlab {
namespace {

using Matrix6 = PosteriorFisherInformation::Matrix6;

// The inverse of a symmetric positive definite J (reciprocal condition
// above BearingFisherInformation's limit), else nullopt.
std::optional<Matrix6> InverseOf(const Matrix6& J) {
  const Eigen::SelfAdjointEigenSolver<Matrix6> eigen(J);
  if (eigen.info() != Eigen::Success) return std::nullopt;
  const auto& lambda = eigen.eigenvalues();  // ascending
  if (!(lambda(5) > 0.0) ||
      !(lambda(0) >
        BearingFisherInformation::kMinReciprocalCondition * lambda(5))) {
    return std::nullopt;
  }
  return Matrix6(eigen.eigenvectors() * lambda.cwiseInverse().asDiagonal() *
                 eigen.eigenvectors().transpose());
}

Matrix6 Symmetric(const Matrix6& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

void PosteriorFisherInformation::Reset() {
  information_.setZero();
  still_.Reset();
}

Matrix6 PosteriorFisherInformation::information() const {
  if (model_.moves()) return information_;
  Matrix6 J = Matrix6::Zero();
  J.topLeftCorner<3, 3>() = still_.information();
  return J;
}

bool PosteriorFisherInformation::AddPrior(const Matrix6& prior) {
  if (!model_.moves()) return still_.AddPrior(prior.topLeftCorner<3, 3>());
  if (!prior.allFinite() || (prior - prior.transpose()).cwiseAbs().maxCoeff() >
                                1e-12 * prior.cwiseAbs().maxCoeff()) {
    return false;
  }
  const std::optional<Matrix6> inverse = InverseOf(Symmetric(prior));
  if (!inverse) return false;
  information_ += *inverse;
  return true;
}

bool PosteriorFisherInformation::AddVelocityPrior(
    const Eigen::Matrix3d& prior) {
  if (!model_.moves()) return true;
  BearingFisherInformation velocity;
  if (!velocity.AddPrior(prior)) return false;
  information_.bottomRightCorner<3, 3>() += velocity.information();
  return true;
}

void PosteriorFisherInformation::AddRangePrior(const Eigen::Vector3d& relative,
                                               double sigma) {
  if (!model_.moves()) return still_.AddRangePrior(relative, sigma);
  BearingFisherInformation position;
  position.AddRangePrior(relative, sigma);
  information_.topLeftCorner<3, 3>() += position.information();
}

void PosteriorFisherInformation::AddBearing(const Eigen::Vector3d& relative,
                                            double sigma, double log_slope) {
  if (!model_.moves()) return still_.AddBearing(relative, sigma, log_slope);
  BearingFisherInformation position;
  position.AddBearing(relative, sigma, log_slope);
  information_.topLeftCorner<3, 3>() += position.information();
}

void PosteriorFisherInformation::Predict(double dt) {
  if (!model_.moves()) return;
  const Matrix6 F = model_.Transition(dt);
  const Matrix6 Q = model_.Noise(dt);
  if (const std::optional<Matrix6> P = InverseOf(information_)) {
    const std::optional<Matrix6> J =
        InverseOf(Symmetric(F * *P * F.transpose() + Q));
    if (J) {
      information_ = Symmetric(*J);
      return;
    }
  }
  if (model_.motion != ObjectMotion::kNearlyConstantVelocity ||
      model_.q == 0.0) {
    // No noise: J' = F^-T J F^-1, F^-1 = [I -dt I; 0 I].
    const Matrix6 F_inverse = model_.Transition(-dt);
    information_ = Symmetric(F_inverse.transpose() * information_ * F_inverse);
    return;
  }
  // J singular (no prior yet) and Q positive definite: the information form.
  const Eigen::LLT<Matrix6> q_llt(Q);
  const Matrix6 Q_inverse = q_llt.solve(Matrix6::Identity());
  const Matrix6 A = information_ + F.transpose() * Q_inverse * F;
  const Eigen::LDLT<Matrix6> a_ldlt(A);
  const Matrix6 B = F.transpose() * Q_inverse;  // D12^T up to the sign
  information_ = Symmetric(Q_inverse - B.transpose() * a_ldlt.solve(B));
}

std::optional<Matrix6> PosteriorFisherInformation::Bound() const {
  if (model_.moves()) return InverseOf(information_);
  const std::optional<Eigen::Matrix3d> position = still_.Bound();
  if (!position) return std::nullopt;
  Matrix6 P = Matrix6::Zero();
  P.topLeftCorner<3, 3>() = *position;
  return P;
}

double PosteriorFisherInformation::PositionRootTraceBound() const {
  if (!model_.moves()) return still_.RootTraceBound();
  const std::optional<Matrix6> P = Bound();
  return P ? std::sqrt(P->topLeftCorner<3, 3>().trace()) : kNaN;
}

double PosteriorFisherInformation::HorizontalRootTraceBound() const {
  const std::optional<Matrix6> P = Bound();
  return P ? std::sqrt((*P)(0, 0) + (*P)(1, 1)) : kNaN;
}

}  // namespace avoidlab
