#pragma once

// Cramér–Rao lower bound on the inertial position of a static object seen
// by bearings (eq 5-6) from a known UAV trajectory, with the world's true
// noise R_k = sigma(r_k)^2 I_2 of eq 16-17 taken as known (docs/NOTES.md §5):
//   J_k = J_{k-1} + H_k^T R_k^-1 H_k,   J_0 = P0^-1 (optional prior, eq 19),
// H_k the bearing Jacobian at the true relative vector. The bound on the
// covariance of any unbiased estimator is J^-1.

#include <Eigen/Core>
#include <optional>

#include "avoidlab/estimators/estimator_options.h"

namespace avoidlab {

class BearingFisherInformation {
 public:
  // J is treated as singular when its smallest eigenvalue is at most this
  // fraction of its largest (reciprocal condition number in the 2-norm).
  // A single bearing leaves the range direction with an eigenvalue of
  // rounding size (~1e-16 relative); information matrices of 1e8 and
  // beyond in condition number are still inverted.
  static constexpr double kMinReciprocalCondition = 1e-14;

  // Forgets all information (no prior, no bearings).
  void Reset();
  // Adds the information P0^-1 of the inertial prior covariance `prior`.
  // Returns false, and adds nothing, unless `prior` is finite, symmetric (to
  // 1e-12 of its largest entry) and positive definite with a smallest
  // eigenvalue above kMinReciprocalCondition times its largest.
  bool AddPrior(const Eigen::Matrix3d& prior);
  // Adds one bearing of the true relative vector `relative` (= p - X) whose
  // azimuth and elevation are independent with std `sigma` [rad]. Ignored
  // (not counted) when sigma is not positive and finite or `relative` lies
  // on the vertical axis, where the azimuth is undefined.
  void AddBearing(const Eigen::Vector3d& relative, double sigma);

  // J, symmetric [1/m^2].
  const Eigen::Matrix3d& information() const { return information_; }
  // Number of bearings added since the last Reset.
  int bearings() const { return bearings_; }
  // The bound J^-1 [m^2] when J passes kMinReciprocalCondition, else nullopt.
  std::optional<Eigen::Matrix3d> Bound() const;
  // sqrt(trace(J^-1)) [m]; NaN when J is singular.
  double RootTraceBound() const;
  // sqrt(u^T J^-1 u) for the unit line of sight u = relative / |relative|
  // [m]: the bound on the range standard deviation, large in the phases
  // where the flight gives no parallax. NaN when J is singular or
  // `relative` is zero.
  double RangeSigmaBound(const Eigen::Vector3d& relative) const;

 private:
  Eigen::Matrix3d information_ = Eigen::Matrix3d::Zero();
  int bearings_ = 0;
};

// The filters' prior of eq 19, options.SphericalPrior(e_R) with
// e_R = options.e_r_fraction * range_guess (as in the EKFs' Initialize),
// mapped into inertial coordinates at the spherical point
// (r, theta, phi) = `spherical_point`: J P0 J^T, J of eq 7
// (SphericalToCartesianJacobian). Symmetrised; positive definite when
// range_guess > 0, r > 0 and |phi| < pi/2.
Eigen::Matrix3d InertialPriorCovariance(const EstimatorOptions& options,
                                        double range_guess,
                                        const Eigen::Vector3d& spherical_point);

}  // namespace avoidlab
