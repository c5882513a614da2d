#pragma once

// Pseudo-linear least-squares position of a static point from bearings taken
// at known positions (docs/NOTES.md §5). Each bearing (theta, phi) from X gives
// two equations linear in p:
//   a1 . (p - X) = 0,  a1 = (sin theta, -cos theta, 0),
//   a2 . (p - X) = 0,  a2 = (sin phi cos theta, sin phi sin theta, -cos phi).
// a1 and a2 are orthonormal and orthogonal to the line of sight, so
// a1 . (p - X) = r cos(phi) sin(d theta) and a2 . (p - X) ~ r sin(d phi) are
// the point's distances off the measured line. No initial guess is needed;
// with noisy bearings the solution is biased (noise enters the equations'
// coefficients), which is why it only starts the nonlinear smoother.

#include <Eigen/Core>
#include <span>

#include "avoidlab/common/status.h"
#include "avoidlab/plant/bearing.h"

namespace avoidlab {

struct PseudoLinearSolution {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // lambda_min / lambda_max of the 3x3 normal matrix (0 when empty).
  double condition = 0.0;
  // condition below the threshold: the bearings do not fix the point (one
  // line of sight, or all of them nearly parallel); `position` is then the
  // minimum-norm least-squares point (the weak directions are left at 0) and
  // not to be trusted.
  bool rank_deficient = true;
};

// Accumulates the normal equations N p = b, N = sum w A^T A, in fixed 3x3
// storage: no allocation per bearing.
class PseudoLinearAccumulator {
 public:
  // Adds one bearing taken at `origin`. The weights multiply the azimuth and
  // elevation equations; 1 / (r cos(phi) sigma)^2 and 1 / (r sigma)^2 with
  // range r and angle noise sigma make them approximately maximum
  // likelihood.
  void Add(const Eigen::Vector3d& origin, const Bearing& bearing,
           double weight_azimuth = 1.0, double weight_elevation = 1.0);
  // Adds a Gaussian prior in information form (Lambda, Lambda mu) to the
  // normal equations; with the weights above, in the same units.
  void AddInformation(const Eigen::Matrix3d& information,
                      const Eigen::Vector3d& information_mean);
  void Reset();
  int count() const { return count_; }
  const Eigen::Matrix3d& normal_matrix() const { return N_; }

  // Solves N p = b; rank-deficient when lambda_min / lambda_max of N is below
  // `min_condition`.
  PseudoLinearSolution Solve(double min_condition) const;

 private:
  Eigen::Matrix3d N_ = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b_ = Eigen::Vector3d::Zero();
  int count_ = 0;
};

// Unweighted pseudo-linear position from matching spans of origins and
// bearings. Error when the spans differ in size, hold a non-finite value, or
// the normal matrix is rank-deficient (the solution is still filled in).
Status PseudoLinearPosition(std::span<const Eigen::Vector3d> origins,
                            std::span<const Bearing> bearings,
                            double min_condition,
                            PseudoLinearSolution* solution);

}  // namespace avoidlab
