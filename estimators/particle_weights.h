#pragma once

// What the particle filters share (particle_filter.h, cv_particle_filter.h):
// the bearing model's update of the log-weights and normalising them (the
// moving-state filter's; the still-object filter has its vectorised kernel,
// particle_bearing_kernel.h), and systematic resampling. Nothing here
// allocates.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"

namespace avoidlab {

// The measurement update of the log-weights by the bearing z seen from
// `uav_position`: particle i (its first three components the inertial
// position p_i) adds log N(z - h(p_i - X); 0, s_i^2 I_2) up to -ln(2 pi),
// h the model's bearing (eq 6b-6c), s_i = sigma(max(r_i, min_range)) at
// its own range (eq 28; sigma is the model's Sigma or a faster form of
// it). Sets `innovation` to the bearing at the weighted mean
// position `mean_position` against z, S the weighted spread of the
// particles' bearings (weights `w`, before this update) plus R at the
// mean's range (applied false). Returns the largest log-weight.
template <class Particle, class SigmaOfRange>
double AddBearingLogLikelihood(
    const BearingModel& model, const std::vector<Particle>& x,
    const std::vector<double>& w, const Eigen::Vector3d& uav_position,
    const Eigen::Vector3d& mean_position, const Bearing& z, double min_range,
    const SigmaOfRange& sigma, std::vector<double>& log_w,
    Innovation& innovation) {
  const Eigen::Vector3d d_mean = mean_position - uav_position;
  const Eigen::Vector2d h_mean = model.Predict(d_mean);
  const Eigen::Vector2d nu = BearingModel::Innovation(z, h_mean);
  Eigen::Matrix2d spread = Eigen::Matrix2d::Zero();
  double max_log_w = -std::numeric_limits<double>::infinity();
  const std::size_t n = x.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = x[i].template head<3>() - uav_position;
    const Eigen::Vector2d h = model.Predict(d);  // eq 6b-6c
    const Eigen::Vector2d dh(WrapAngle(h(0) - h_mean(0)), h(1) - h_mean(1));
    spread.noalias() += (w[i] * dh) * dh.transpose();
    const double s = sigma(std::max(d.norm(), min_range));
    const Eigen::Vector2d e = BearingModel::Innovation(z, h);
    log_w[i] += -0.5 * e.squaredNorm() / (s * s) - 2.0 * std::log(s);
    max_log_w = std::max(max_log_w, log_w[i]);
  }
  const double s_mean = sigma(d_mean.norm());
  innovation = {nu, spread + Eigen::Matrix2d::Identity() * (s_mean * s_mean),
                true, false};
  return max_log_w;
}

// Normalises `log_w` (max_log_w its largest entry, finite) in the log
// domain and writes the weights `w` (sum 1); returns the effective sample
// size 1 / sum w_i^2.
inline double NormalizeLogWeights(std::vector<double>& log_w,
                                  std::vector<double>& w, double max_log_w) {
  const std::size_t n = log_w.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] = std::exp(log_w[i] - max_log_w);
    sum += w[i];
  }
  const double log_sum = max_log_w + std::log(sum);
  double sum_squares = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    w[i] /= sum;
    log_w[i] -= log_sum;
    sum_squares += w[i] * w[i];
  }
  return 1.0 / sum_squares;
}

// Systematic resampling's choice: N evenly spaced points (u0 + i) / N on
// the cumulative weights `w` (N of them), u0 uniform in (0, 1); copy(i, j)
// makes particle j the i-th copy, for i = 0 .. N - 1 in order.
template <class Copy>
void SystematicSelect(double u0, const std::vector<double>& w,
                      const Copy& copy) {
  const std::size_t n = w.size();
  const double step = 1.0 / static_cast<double>(n);
  double cumulative = w[0];
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (u0 + static_cast<double>(i)) * step;
    while (u > cumulative && j + 1 < n) cumulative += w[++j];
    copy(i, j);
  }
}

// Systematic resampling (SystematicSelect): the copies replace `particles`
// (`scratch` is their storage, swapped in), and every weight becomes 1 / N.
template <class Particle>
void SystematicResample(double u0, std::vector<Particle>& particles,
                        std::vector<Particle>& scratch,
                        std::vector<double>& log_w, std::vector<double>& w) {
  SystematicSelect(
      u0, w, [&](std::size_t i, std::size_t j) { scratch[i] = particles[j]; });
  std::swap(particles, scratch);
  const std::size_t n = particles.size();
  const double step = 1.0 / static_cast<double>(n);
  const double uniform_log_w = -std::log(static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    log_w[i] = uniform_log_w;
    w[i] = step;
  }
}

}  // namespace avoidlab
