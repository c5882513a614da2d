#pragma once

// Weighted Gaussians and the moments of their mixture, for the
// range-parameterised EKF bank (range_parameterised_ekf.h): its reported
// estimate and innovation are the moment-matched Gaussian of its
// components, and two components are merged into theirs. Fixed-size types,
// no allocation.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

namespace avoidlab {

template <int n>
struct WeightedGaussian {
  double weight = 0.0;
  Eigen::Matrix<double, n, 1> mean = Eigen::Matrix<double, n, 1>::Zero();
  Eigen::Matrix<double, n, n> covariance = Eigen::Matrix<double, n, n>::Zero();
};

// The moment-matched Gaussian of the mixture: weight W = sum w_i, mean
// m = sum w_i x_i / W, covariance sum w_i (P_i + (x_i - m)(x_i - m)^T) / W.
// The weights need not sum to 1; W must be positive.
template <int n>
WeightedGaussian<n> MomentMatch(std::span<const WeightedGaussian<n>> parts) {
  WeightedGaussian<n> out;
  for (const WeightedGaussian<n>& p : parts) {
    out.weight += p.weight;
    out.mean += p.weight * p.mean;
  }
  out.mean /= out.weight;
  for (const WeightedGaussian<n>& p : parts) {
    const Eigen::Matrix<double, n, 1> d = p.mean - out.mean;
    out.covariance += p.weight * (p.covariance + d * d.transpose());
  }
  out.covariance /= out.weight;
  return out;
}

// Two components replaced by one with the same weight, mean and
// covariance: the mixture's moments are unchanged.
template <int n>
WeightedGaussian<n> Merge(const WeightedGaussian<n>& a,
                          const WeightedGaussian<n>& b) {
  const WeightedGaussian<n> parts[] = {a, b};
  return MomentMatch<n>(parts);
}

// (a - b)^T (P_a + P_b)^-1 (a - b): how far apart two components are in
// the sum of their covariances (infinite when the sum is not positive
// definite).
template <int n>
double SquaredDistance(const WeightedGaussian<n>& a,
                       const WeightedGaussian<n>& b) {
  const Eigen::LLT<Eigen::Matrix<double, n, n>> llt(a.covariance +
                                                    b.covariance);
  if (llt.info() != Eigen::Success)
    return std::numeric_limits<double>::infinity();
  const Eigen::Matrix<double, n, 1> d = a.mean - b.mean;
  return d.dot(llt.solve(d));
}

// log N(x; 0, S) for a positive definite S (NaN otherwise).
template <int n>
double LogGaussianDensity(const Eigen::Matrix<double, n, 1>& x,
                          const Eigen::Matrix<double, n, n>& S) {
  const Eigen::LLT<Eigen::Matrix<double, n, n>> llt(S);
  if (llt.info() != Eigen::Success)
    return std::numeric_limits<double>::quiet_NaN();
  const Eigen::Matrix<double, n, 1> y =
      llt.matrixL().solve(x);  // y^T y = x^T S^-1 x
  // The stored factor's diagonal is L's.
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return -0.5 * (n * std::log(2.0 * std::numbers::pi) + log_det + y.dot(y));
}

}  // namespace avoidlab
