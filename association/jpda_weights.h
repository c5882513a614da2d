#pragma once

// Joint probabilistic data association (JPDA; Fortmann, Bar-Shalom &
// Scheffe 1983), parametric: several tracks whose gates share detections
// weigh each detection by the probability of the joint events in which it
// is the track's, an event assigning each detection to at most one track
// and each track at most one detection. With clutter density lambda, an
// event theta has
//   P(theta) ∝ prod_{(i,j) in theta} P_D N(nu_ij; 0, S_i) / lambda
//              * prod_{i unassigned} (1 - P_D P_G),
// and beta_ij is the sum of P(theta) over the events holding (i, j),
// beta_i0 over those leaving track i without a detection. One track is
// PDA (pda_weights.h). Every factor is multiplied by lambda, per track, so
// that lambda = 0 (no clutter) is its limit, and summed in logs.

#include <Eigen/Core>
#include <optional>

namespace avoidlab {

// `log_assigned(i, j)`: log(P_D N(nu_ij; 0, S_i)) for detection j inside
// track i's gate, -infinity outside it; `log_unassigned`: log((1 - P_D
// P_G) lambda) (-infinity when it is 0). Returns beta, tracks x
// (detections + 1): column 0 the probability that track i took no
// detection, column j + 1 that it took detection j; a track with no
// detection in its gate, or every event impossible, gets beta_i0 = 1.
// nullopt when the feasible events exceed `max_events` (the caller falls
// back to PDA per track).
std::optional<Eigen::MatrixXd> JpdaWeights(const Eigen::MatrixXd& log_assigned,
                                           double log_unassigned,
                                           long long max_events = 200000);

}  // namespace avoidlab
