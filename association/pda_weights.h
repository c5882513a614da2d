#pragma once

// Probabilistic data association (PDA; Bar-Shalom & Tse 1975, and
// Bar-Shalom, Willett & Tian, "Tracking and Data Fusion", the parametric
// PDA): instead of committing to one detection, a track is updated with
// every detection in its gate, weighted by the probability that it is the
// object's. With m gated detections, innovations nu_i and innovation
// covariance S, the likelihood ratio of detection i against clutter is
//   L_i = P_D N(nu_i; 0, S) / lambda
//       = P_D exp(-nu_i' S^-1 nu_i / 2) / (sqrt(det(2 pi S)) lambda),
// and the association probabilities are
//   beta_i = L_i / (1 - P_D P_G + sum_j L_j),           i = 1..m,
//   beta_0 = (1 - P_D P_G) / (1 - P_D P_G + sum_j L_j),  none is the object's.
// The update then uses the combined innovation nu = sum_i beta_i nu_i (and
// the covariance spread term the filter adds, not computed here).

#include <Eigen/Core>
#include <span>
#include <vector>

namespace avoidlab {

struct PdaParameters {
  double detection_probability = 1.0;  // P_D, in [0, 1]
  double gate_probability = 1.0;       // P_G, the gate's probability mass
  // lambda: false alarms per unit measurement volume (per rad^2 for
  // bearings), >= 0 and finite.
  double clutter_density = 0.0;
};

// `nis[i]`: the normalised innovation squared nu_i' S^-1 nu_i of gated
// detection i (>= 0; +infinity counts as a zero likelihood);
// `sqrt_det_2pi_s`: sqrt(det(2 pi S)), the Gaussian's normaliser (> 0,
// finite). Returns beta of size nis.size() + 1: beta[0] the probability that
// none of the detections is the object's, beta[i + 1] that detection i is.
//
// The ratios are evaluated multiplied through by lambda and in the log
// domain (log-sum-exp), so a large nis neither underflows nor gives 0 / 0:
//   beta_i = P_D e^{-nis_i / 2} / sqrt_det_2pi_s / D,
//   beta_0 = (1 - P_D P_G) lambda / D, D the sum of the m + 1 numerators.
// lambda = 0 (no clutter) is the limit lambda -> 0: with a detection of
// nonzero likelihood, beta_0 = 0 and beta_i = e^{-nis_i / 2} / sum_j
// e^{-nis_j / 2} (a detection in the gate must be the object's, whatever
// P_D P_G). No detections give beta = {1}; so does the degenerate case in
// which every numerator is 0 (e.g. P_D = 0 and no clutter): beta_0 = 1,
// the prediction is kept.
//
// Throws std::invalid_argument when a parameter is outside the ranges above
// or a nis is NaN or negative.
std::vector<double> PdaWeights(std::span<const double> nis,
                               double sqrt_det_2pi_s, const PdaParameters& p);

// The combined innovation sum_i beta[i + 1] nu_i (beta from PdaWeights, of
// size innovations.size() + 1; beta[0] weights the zero innovation of "no
// detection is the object's"). Throws std::invalid_argument when the sizes
// do not match.
Eigen::Vector2d PdaCombinedInnovation(
    std::span<const Eigen::Vector2d> innovations, std::span<const double> beta);

}  // namespace avoidlab
