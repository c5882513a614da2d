#pragma once

// The bookkeeping every particle filter shares (particle_filter.h,
// cv_particle_filter.h): normalising the log-weights after an update, and
// systematic resampling. Nothing here allocates.

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace avoidlab {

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

// Systematic resampling: N evenly spaced points (u0 + i) / N on the
// cumulative weights `w`, u0 uniform in (0, 1); the copies replace
// `particles` (`scratch` is their storage, swapped in), and every weight
// becomes 1 / N.
template <class Particle>
void SystematicResample(double u0, std::vector<Particle>& particles,
                        std::vector<Particle>& scratch,
                        std::vector<double>& log_w, std::vector<double>& w) {
  const std::size_t n = particles.size();
  const double step = 1.0 / static_cast<double>(n);
  double cumulative = w[0];
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (u0 + static_cast<double>(i)) * step;
    while (u > cumulative && j + 1 < n) cumulative += w[++j];
    scratch[i] = particles[j];
  }
  std::swap(particles, scratch);
  const double uniform_log_w = -std::log(static_cast<double>(n));
  for (std::size_t i = 0; i < n; ++i) {
    log_w[i] = uniform_log_w;
    w[i] = step;
  }
}

}  // namespace avoidlab
