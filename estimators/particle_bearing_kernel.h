#pragma once

// The particle filter's arithmetic per particle (particle_filter.h), over
// particles stored by component: the bearing errors and the Gaussian
// likelihood's terms of an update, and the weights' rescaling by them.
// Compiled on its own (estimators/CMakeLists.txt) so that the compiler
// vectorises the loops, at the widest vector unit the CPU has (chosen at run
// time); every lane does the same IEEE operations in the same order, and a
// sum over the particles is kept in four partial sums (particle i in sum
// i mod 4) added in one fixed order, so the bits do not depend on the
// width (docs/performance.md, The particle filter's update). Nothing here
// allocates.

#include <Eigen/Core>
#include <cstddef>

#include "avoidlab/plant/bearing.h"

namespace avoidlab {

// Particle i is at (x[i], y[i], z[i]), i < count [m, F_I].
struct ParticleColumns {
  const double* x = nullptr;
  const double* y = nullptr;
  const double* z = nullptr;
  std::size_t count = 0;
};

// eq 16-17 as the particle filter evaluates it: sigma(r) = scale (1 -
// exp(r log_delta)) at r = max(range, min_range).
struct RangeDependentSigma {
  double scale = 0.0;      // m0 w_v / 300
  double log_delta = 0.0;  // ln delta
  double min_range = 0.0;  // [m]
};

// Per-particle outputs of BearingLikelihoodTerms, arrays of `count`.
struct BearingLikelihoodOutput {
  double* azimuth_error = nullptr;     // z_theta - theta_i, in [-pi, pi]
  double* elevation_error = nullptr;   // z_phi - phi_i
  double* exponent = nullptr;          // -|e_i|^2 / (2 s_i^2)
  double* inverse_variance = nullptr;  // 1 / s_i^2
};

// For each particle, d_i = p_i - uav_position and its bearing h(d_i) (eq
// 6b-6c): the error e_i = z - h(d_i), found as the angles of d_i turned into
// the measured line of sight (so wrapped without a reduction), and the
// terms of log N(e_i; 0, s_i^2 I_2) = exponent + ln(inverse_variance) -
// ln(2 pi), s_i = sigma at |d_i| (eq 28).
void BearingLikelihoodTerms(const ParticleColumns& particles,
                            const Eigen::Vector3d& uav_position,
                            const Bearing& measured,
                            const RangeDependentSigma& sigma,
                            const BearingLikelihoodOutput& out);

// The weighted spread about the mean's bearing of the particles' bearings
// h_i, from the errors of BearingLikelihoodTerms (h_i - h_mean = nu - e_i,
// the azimuth wrapped), weights `w` (sum 1), and the largest exponent.
struct BearingSpread {
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  double largest_exponent = 0.0;
};
BearingSpread SpreadOfBearings(const double* azimuth_error,
                               const double* elevation_error,
                               const double* exponent, const double* w,
                               const Eigen::Vector2d& nu, std::size_t count);

// weights[i] <- weights[i] inverse_variance[i] exp(exponent[i] - shift):
// the update of the weights by the likelihood, shifted by the largest
// exponent so that the best particle's factor is its 1 / s^2 (exp
// underflows to 0 below e^-708). Returns the sum of the new weights.
double ScaleWeightsByLikelihood(const double* exponent,
                                const double* inverse_variance, double shift,
                                std::size_t count, double* weights);

// weights[i] <- weights[i] / sum; returns the sum of their squares.
double NormalizeWeights(double sum, std::size_t count, double* weights);

// The weighted mean and covariance of the particles (weights w, sum 1).
void WeightedMoments(const ParticleColumns& particles, const double* w,
                     Eigen::Vector3d& mean, Eigen::Matrix3d& covariance);

// normals[k] = sqrt(-2 ln u_2k) cos(2 pi u_2k+1), u = uniforms (2 count of
// them): Box-Muller as StepDraws::Normal takes it, with the kernel's ln and
// cos (within a few units in the last place of it, not bit for bit).
void BoxMullerNormals(const double* uniforms, std::size_t count,
                      double* normals);

// The kernel's elementary functions one by one, for their accuracy tests.
double KernelExp(double x);
double KernelAtan2(double y, double x);
double KernelLog(double x);
double KernelCos2Pi(double u);

}  // namespace avoidlab
