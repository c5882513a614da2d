#pragma once

// The scaled unscented transform of a 3-state Gaussian (Julier & Uhlmann
// 1997; Wan & van der Merwe 2000), with angle-aware means and wrapped
// residuals for the components that are angles: the sigma points, their
// weights, and the weighted mean and covariance of transformed points.
// Fixed-size throughout: nothing here allocates.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>

#include "avoidlab/estimators/ukf_options.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

inline constexpr int kUkfStates = 3;
inline constexpr int kSigmaPoints = 2 * kUkfStates + 1;

template <int N>
using SigmaSet = Eigen::Matrix<double, N, kSigmaPoints>;

// Weights of the 2n + 1 points: lambda = alpha^2 (n + kappa) - n, the
// points at x and x +- sqrt(n + lambda) L_i (L L^T = P), mean weights
// lambda / (n + lambda) at the centre and 1 / (2 (n + lambda)) elsewhere,
// covariance weight at the centre lambda / (n + lambda) + 1 - alpha^2 + beta.
struct UnscentedWeights {
  double spread = 0.0;  // sqrt(n + lambda)
  double mean0 = 0.0;
  double cov0 = 0.0;
  double other = 0.0;  // every non-centre point, mean and covariance

  static UnscentedWeights Of(const UkfOptions& o) {
    const double n = kUkfStates;
    const double n_lambda = o.alpha * o.alpha * (n + o.kappa);
    UnscentedWeights w;
    w.spread = std::sqrt(n_lambda);
    w.mean0 = (n_lambda - n) / n_lambda;
    w.cov0 = w.mean0 + 1.0 - o.alpha * o.alpha + o.beta;
    w.other = 0.5 / n_lambda;
    return w;
  }
  double Mean(int i) const { return i == 0 ? mean0 : other; }
  double Covariance(int i) const { return i == 0 ? cov0 : other; }
};

// a - b, angle components wrapped to (-pi, pi].
template <int N>
Eigen::Matrix<double, N, 1> WrappedResidual(
    const Eigen::Matrix<double, N, 1>& a, const Eigen::Matrix<double, N, 1>& b,
    const std::array<bool, N>& angle) {
  Eigen::Matrix<double, N, 1> d = a - b;
  for (int j = 0; j < N; ++j) {
    if (angle[j]) d(j) = WrapAngle(d(j));
  }
  return d;
}

// Sigma points of N(x, P); false when P is not positive definite.
inline bool DrawSigmaPoints(const Eigen::Vector3d& x, const Eigen::Matrix3d& P,
                            const UnscentedWeights& w,
                            SigmaSet<kUkfStates>& points) {
  const Eigen::LLT<Eigen::Matrix3d> llt(P);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix3d L = w.spread * llt.matrixL().toDenseMatrix();
  points.col(0) = x;
  for (int i = 0; i < kUkfStates; ++i) {
    points.col(1 + i) = x + L.col(i);
    points.col(1 + kUkfStates + i) = x - L.col(i);
  }
  return true;
}

// The weighted mean of the points. An angle is averaged as the centre
// point's angle plus the weighted mean of every point's wrapped difference
// from it, so points straddling +-pi average near pi, not near 0; the mean
// is then wrapped. Without wrapping this is the plain weighted mean (the
// weights sum to 1).
template <int N>
Eigen::Matrix<double, N, 1> AngleAwareMean(const SigmaSet<N>& points,
                                           const UnscentedWeights& w,
                                           const std::array<bool, N>& angle) {
  const Eigen::Matrix<double, N, 1> centre = points.col(0);
  Eigen::Matrix<double, N, 1> mean = centre;
  for (int i = 0; i < kSigmaPoints; ++i) {
    const Eigen::Matrix<double, N, 1> p = points.col(i);
    mean += w.Mean(i) * WrappedResidual<N>(p, centre, angle);
  }
  for (int j = 0; j < N; ++j) {
    if (angle[j]) mean(j) = WrapAngle(mean(j));
  }
  return mean;
}

// sum_i Wc_i (a_i - a_mean)(b_i - b_mean)^T with wrapped residuals.
template <int N, int M>
Eigen::Matrix<double, N, M> CrossCovariance(
    const SigmaSet<N>& a, const Eigen::Matrix<double, N, 1>& a_mean,
    const std::array<bool, N>& a_angle, const SigmaSet<M>& b,
    const Eigen::Matrix<double, M, 1>& b_mean,
    const std::array<bool, M>& b_angle, const UnscentedWeights& w) {
  Eigen::Matrix<double, N, M> C = Eigen::Matrix<double, N, M>::Zero();
  for (int i = 0; i < kSigmaPoints; ++i) {
    const Eigen::Matrix<double, N, 1> pa = a.col(i);
    const Eigen::Matrix<double, M, 1> pb = b.col(i);
    C.noalias() += w.Covariance(i) * WrappedResidual<N>(pa, a_mean, a_angle) *
                   WrappedResidual<M>(pb, b_mean, b_angle).transpose();
  }
  return C;
}

}  // namespace avoidlab
