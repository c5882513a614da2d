#pragma once

// Options of the batch Ceres smoother ([estimator.smoother]). The smoother
// fits the obstacle's inertial position to the stored bearings by weighted
// nonlinear least squares (docs/NOTES.md §5); these fields bound its cost per
// step (cadence, window, marginal prior) and set its solver.

#include <array>
#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// Robust loss on each whitened bearing residual (Ceres HuberLoss /
// CauchyLoss with scale `loss_scale`).
enum class RobustLoss { kNone = 0, kHuber = 1, kCauchy = 2 };
inline constexpr std::array<std::string_view, 3> kRobustLossNames = {
    "none", "huber", "cauchy"};

// What happens to a bearing that leaves the sliding window.
//   binned:   it joins a bin of bin_size consecutive old bearings, which
//             stays a nonlinear residual (one bearing from the bin's mean
//             UAV position, noise sigma / sqrt(n)), re-linearised at every
//             solve like the window's bearings;
//   marginal: it is folded into a Gaussian prior on the position,
//             linearised once, at the estimate of that moment;
//   dropped:  its information is lost.
enum class SmootherHistory { kBinned = 0, kMarginal = 1, kDropped = 2 };
inline constexpr std::array<std::string_view, 3> kSmootherHistoryNames = {
    "binned", "marginal", "dropped"};

struct BatchSmootherOptions {
  // Its section, [estimator.smoother] (options_section.h).
  static constexpr std::string_view kSection = "smoother";
  static constexpr std::string_view kSectionDoc =
      "Batch Ceres smoother: cadence, window, marginal prior, solver.";

  // Solve after every `cadence`-th measurement update (1 = every update).
  int cadence = 10;
  // Wall-clock cap of one Ceres solve [s]; 0 = none. A solve cut short is
  // non-converged (counted, estimate kept), and results then depend on the
  // machine: leave 0 for reproducible studies.
  double max_solve_time = 0.0;
  // Sliding window: the last `window` bearings are kept as residuals
  // (0 = all bearings, the buffer then grows with the flight).
  int window = 250;
  // What becomes of a bearing that leaves the window (SmootherHistory), and
  // the number of consecutive old bearings per bin.
  SmootherHistory history = SmootherHistory::kBinned;
  int bin_size = 25;
  // Every basin_check-th solve (0 = never) also solves from two range
  // hypotheses, the solution's point at half and at twice its range along
  // the newest line of sight, and keeps the solution of least negative
  // log-likelihood: a guard against a wrong local minimum.
  int basin_check = 50;
  // Gaussian prior from the first bearing and the range guess: mean
  // uav + r_hat u, covariance eq 19 mapped into F_I.
  bool use_range_prior = true;
  RobustLoss robust_loss = RobustLoss::kNone;
  double loss_scale = 3.0;  // robust loss scale, in sigmas
  // Ceres iterations per solve.
  int max_iterations = 100;
  // Passes per solve call: each freezes sigma(r) of eq 16-17 at the current
  // estimate and solves; the next refreshes sigma from the new estimate
  // (docs/NOTES.md §5). A pass is skipped once no sigma_k changes by more
  // than 0.1 %.
  int weight_refresh = 2;
  // Ceres function tolerance: relative cost change that ends a solve.
  double function_tolerance = 1e-8;
  // lambda_min / lambda_max of the bearings' information below which the
  // geometry counts as unobservable (rank-deficient).
  double min_rank_condition = 1e-6;

  void DescribeFields(FieldVisitor& v);  // batch_smoother.cc
  Status Validate() const {
    return CheckOptionFields(*this, "estimator.smoother");
  }
};

}  // namespace avoidlab
