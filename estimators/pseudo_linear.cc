#include "avoidlab/estimators/pseudo_linear.h"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "avoidlab/common/fields.h"

namespace avoidlab {

void PseudoLinearAccumulator::Add(const Eigen::Vector3d& origin,
                                  const Bearing& bearing, double weight_azimuth,
                                  double weight_elevation) {
  const double st = std::sin(bearing.azimuth), ct = std::cos(bearing.azimuth);
  const double sp = std::sin(bearing.elevation),
               cp = std::cos(bearing.elevation);
  // The two equations of docs/NOTES.md §5: a . p = a . X.
  const Eigen::Vector3d a1(st, -ct, 0.0);
  const Eigen::Vector3d a2(sp * ct, sp * st, -cp);
  N_.noalias() += weight_azimuth * a1 * a1.transpose() +
                  weight_elevation * a2 * a2.transpose();
  b_ += weight_azimuth * a1.dot(origin) * a1 +
        weight_elevation * a2.dot(origin) * a2;
  ++count_;
}

void PseudoLinearAccumulator::AddInformation(
    const Eigen::Matrix3d& information,
    const Eigen::Vector3d& information_mean) {
  N_ += information;
  b_ += information_mean;
}

void PseudoLinearAccumulator::Reset() {
  N_.setZero();
  b_.setZero();
  count_ = 0;
}

PseudoLinearSolution PseudoLinearAccumulator::Solve(
    double min_condition) const {
  PseudoLinearSolution s;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(N_);
  if (eig.info() != Eigen::Success) return s;
  const Eigen::Vector3d lambda = eig.eigenvalues();  // ascending
  if (!(lambda(2) > 0.0) || !lambda.allFinite()) return s;
  s.condition = std::max(lambda(0), 0.0) / lambda(2);
  s.rank_deficient = !(s.condition >= min_condition);
  // Solve in the eigenbasis; directions below the threshold get no update
  // (the pseudo-inverse), so a rank-deficient solution stays finite.
  const Eigen::Vector3d c = eig.eigenvectors().transpose() * b_;
  Eigen::Vector3d y = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (lambda(i) > min_condition * lambda(2)) y(i) = c(i) / lambda(i);
  }
  s.position = eig.eigenvectors() * y;
  return s;
}

Status PseudoLinearPosition(std::span<const Eigen::Vector3d> origins,
                            std::span<const Bearing> bearings,
                            double min_condition,
                            PseudoLinearSolution* solution) {
  if (origins.size() != bearings.size()) {
    return Status::Error(
        fmt::format("pseudo_linear: {} origins but {} bearings", origins.size(),
                    bearings.size()));
  }
  PseudoLinearAccumulator acc;
  for (std::size_t k = 0; k < origins.size(); ++k) {
    if (!origins[k].allFinite() || !std::isfinite(bearings[k].azimuth) ||
        !std::isfinite(bearings[k].elevation)) {
      return Status::Error(
          fmt::format("pseudo_linear: non-finite input at bearing {}", k));
    }
    acc.Add(origins[k], bearings[k]);
  }
  *solution = acc.Solve(min_condition);
  if (solution->rank_deficient) {
    return Status::Error(fmt::format(
        "pseudo_linear: rank-deficient normal matrix (condition {} < {})",
        FormatReal(solution->condition), FormatReal(min_condition)));
  }
  return Status::Ok();
}

}  // namespace avoidlab
