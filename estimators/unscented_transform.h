#pragma once

// The scaled unscented transform of an S-state Gaussian (3 for the
// still-object filters, 6 for cv_ukf) (Julier & Uhlmann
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

// N rows (a point's dimension) by the 2S + 1 points of an S-state set.
template <int N, int Points = kSigmaPoints>
using SigmaSet = Eigen::Matrix<double, N, Points>;

// Weights of the 2n + 1 points: lambda = alpha^2 (n + kappa) - n, the
// points at x and x +- sqrt(n + lambda) L_i (L L^T = P), mean weights
// lambda / (n + lambda) at the centre and 1 / (2 (n + lambda)) elsewhere,
// covariance weight at the centre lambda / (n + lambda) + 1 - alpha^2 + beta.
struct UnscentedWeights {
  double spread = 0.0;  // sqrt(n + lambda)
  double mean0 = 0.0;
  double cov0 = 0.0;
  double other = 0.0;  // every non-centre point, mean and covariance

  // For n states (3: the still-object filters; 6: cv_ukf).
  static UnscentedWeights Of(const UkfOptions& o, int states = kUkfStates) {
    const double n = states;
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

// Sigma points of N(x, P), S states; false when P is not positive
// definite.
template <int S>
bool DrawSigmaPoints(const Eigen::Matrix<double, S, 1>& x,
                     const Eigen::Matrix<double, S, S>& P,
                     const UnscentedWeights& w,
                     SigmaSet<S, 2 * S + 1>& points) {
  const Eigen::LLT<Eigen::Matrix<double, S, S>> llt(P);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix<double, S, S> L =
      w.spread * llt.matrixL().toDenseMatrix();
  points.col(0) = x;
  for (int i = 0; i < S; ++i) {
    points.col(1 + i) = x + L.col(i);
    points.col(1 + S + i) = x - L.col(i);
  }
  return true;
}

// The weighted mean of the points. An angle is averaged as the centre
// point's angle plus the weighted mean of every point's wrapped difference
// from it, so points straddling +-pi average near pi, not near 0; the mean
// is then wrapped. Without wrapping this is the plain weighted mean (the
// weights sum to 1).
template <int N, int Points>
Eigen::Matrix<double, N, 1> AngleAwareMean(const SigmaSet<N, Points>& points,
                                           const UnscentedWeights& w,
                                           const std::array<bool, N>& angle) {
  const Eigen::Matrix<double, N, 1> centre = points.col(0);
  Eigen::Matrix<double, N, 1> mean = centre;
  for (int i = 0; i < Points; ++i) {
    const Eigen::Matrix<double, N, 1> p = points.col(i);
    mean += w.Mean(i) * WrappedResidual<N>(p, centre, angle);
  }
  for (int j = 0; j < N; ++j) {
    if (angle[j]) mean(j) = WrapAngle(mean(j));
  }
  return mean;
}

// sum_i Wc_i (a_i - a_mean)(b_i - b_mean)^T with wrapped residuals.
template <int N, int M, int Points>
Eigen::Matrix<double, N, M> CrossCovariance(
    const SigmaSet<N, Points>& a, const Eigen::Matrix<double, N, 1>& a_mean,
    const std::array<bool, N>& a_angle, const SigmaSet<M, Points>& b,
    const Eigen::Matrix<double, M, 1>& b_mean,
    const std::array<bool, M>& b_angle, const UnscentedWeights& w) {
  Eigen::Matrix<double, N, M> C = Eigen::Matrix<double, N, M>::Zero();
  for (int i = 0; i < Points; ++i) {
    const Eigen::Matrix<double, N, 1> pa = a.col(i);
    const Eigen::Matrix<double, M, 1> pb = b.col(i);
    C.noalias() += w.Covariance(i) * WrappedResidual<N>(pa, a_mean, a_angle) *
                   WrappedResidual<M>(pb, b_mean, b_angle).transpose();
  }
  return C;
}

}  // namespace avoidlab
