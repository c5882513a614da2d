#include "avoidlab/association/pda_weights.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace avoidlab {
namespace {

bool IsProbability(double x) { return x >= 0.0 && x <= 1.0; }

}  // namespace

std::vector<double> PdaWeights(std::span<const double> nis,
                               double sqrt_det_2pi_s, const PdaParameters& p) {
  if (!IsProbability(p.detection_probability) ||
      !IsProbability(p.gate_probability)) {
    throw std::invalid_argument("PdaWeights: P_D and P_G must be in [0, 1]");
  }
  if (!(p.clutter_density >= 0.0) || !std::isfinite(p.clutter_density)) {
    throw std::invalid_argument(
        "PdaWeights: clutter density must be finite and >= 0");
  }
  if (!(sqrt_det_2pi_s > 0.0) || !std::isfinite(sqrt_det_2pi_s)) {
    throw std::invalid_argument(
        "PdaWeights: sqrt(det(2 pi S)) must be finite and > 0");
  }
  for (double q : nis) {
    if (!(q >= 0.0)) {
      throw std::invalid_argument("PdaWeights: a nis is negative or NaN");
    }
  }
  if (nis.empty()) return {1.0};

  // Logs of the numerators, each multiplied by lambda (see the header); a
  // zero factor gives -infinity, which exp maps back to 0.
  const double log_zero = -std::numeric_limits<double>::infinity();
  auto safe_log = [&](double x) { return x > 0.0 ? std::log(x) : log_zero; };
  std::vector<double> log_terms(nis.size() + 1);
  const double miss =
      std::max(1.0 - p.detection_probability * p.gate_probability, 0.0);
  log_terms[0] = safe_log(miss) + safe_log(p.clutter_density);
  const double log_scale =
      safe_log(p.detection_probability) - std::log(sqrt_det_2pi_s);
  for (size_t i = 0; i < nis.size(); ++i) {
    log_terms[i + 1] = log_scale - 0.5 * nis[i];
  }

  // log-sum-exp: divide every term by the largest before exponentiating.
  const double largest = *std::max_element(log_terms.begin(), log_terms.end());
  std::vector<double> beta(log_terms.size(), 0.0);
  if (largest == log_zero) {
    beta[0] = 1.0;
    return beta;
  }
  double sum = 0.0;
  for (size_t i = 0; i < beta.size(); ++i) {
    beta[i] = std::exp(log_terms[i] - largest);
    sum += beta[i];
  }
  for (double& b : beta) b /= sum;  // sum >= 1: the largest term is e^0
  return beta;
}

Eigen::Vector2d PdaCombinedInnovation(
    std::span<const Eigen::Vector2d> innovations,
    std::span<const double> beta) {
  if (beta.size() != innovations.size() + 1) {
    throw std::invalid_argument(
        "PdaCombinedInnovation: beta must have one more entry than the "
        "innovations");
  }
  Eigen::Vector2d combined = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < innovations.size(); ++i) {
    combined += beta[i + 1] * innovations[i];
  }
  return combined;
}

}  // namespace avoidlab
