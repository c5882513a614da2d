#pragma once

// Cramér–Rao lower bound on the inertial position of a static object seen
// by bearings (eq 5-6) from a known UAV trajectory, with the world's true
// noise R_k = sigma(r_k)^2 I_2 of eq 16-17 taken as known (docs/NOTES.md §5):
//   J_k = J_{k-1} + H_k^T R_k^-1 H_k + 4 (d log sigma / d r)^2 u_k u_k^T
// (every bearing, the first included; the last term is what the size of
// range-dependent noise tells about the range), H_k the bearing Jacobian
// and u_k the line of sight at the true relative vector, optionally plus the
// information of the range guess along the first line of sight u_1,
// u_1 u_1^T / sigma_g^2 (RangeGuessSigma; docs/compare.md, What the bound
// assumes). The bound on the covariance of any unbiased estimator is J^-1.

#include <Eigen/Core>
#include <optional>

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
  // Adds the information of a range measurement along the line of sight of
  // `relative` with std `sigma` [m]: u u^T / sigma^2, u = relative /
  // |relative|. Ignored when sigma is not positive and finite or `relative` is
  // zero.
  void AddRangePrior(const Eigen::Vector3d& relative, double sigma);
  // Adds one bearing of the true relative vector `relative` (= p - X) whose
  // azimuth and elevation are independent with std `sigma` [rad]:
  // H^T H / sigma^2, plus, when the noise depends on the range with
  // d log sigma / d r = `log_slope` [1/m] (eq 16-17), the information its
  // size carries about the range, 4 log_slope^2 u u^T (two Gaussian
  // components whose variance depends on the parameter). Ignored (not
  // counted) when sigma is not positive and finite or `relative` lies on
  // the vertical axis, where the azimuth is undefined.
  void AddBearing(const Eigen::Vector3d& relative, double sigma,
                  double log_slope = 0.0);

  // J, symmetric [1/m^2].
  const Eigen::Matrix3d& information() const { return information_; }
  // Number of bearings added since the last Reset.
  int bearings() const { return bearings_; }
  // The bound J^-1 [m^2] when J passes kMinReciprocalCondition, else nullopt.
  std::optional<Eigen::Matrix3d> Bound() const { return Invert(information_); }
  // The inverse of a symmetric information matrix that passes
  // kMinReciprocalCondition, else nullopt.
  static std::optional<Eigen::Matrix3d> Invert(const Eigen::Matrix3d& J);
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

// The standard deviation [m] of the world's range guess of an object at
// true range `range`: the scenario draws the guess uniformly within
// +-range_guess_error of the truth (scenario.range_guess_error), so its
// error has std range_guess_error * range / sqrt(3) (0.29 x the range for
// the default +-50 %). The bound treats the guess as a Gaussian range
// measurement of that std, the least informative distribution of that
// variance.
double RangeGuessSigma(double range, double range_guess_error);

}  // namespace avoidlab
