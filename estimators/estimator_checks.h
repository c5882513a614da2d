#pragma once

// The checks every estimator makes on its inputs and results, written once:
// one wording and one failure code per kind of trouble, so runs.csv and
// summary.json count the same failure the same way whatever the estimator.

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <string_view>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/status.h"
#include "avoidlab/plant/bearing.h"

namespace avoidlab {

// A finite covariance with a Cholesky factorisation.
template <int N>
bool IsPositiveDefinite(const Eigen::Matrix<double, N, N>& P) {
  return P.allFinite() &&
         Eigen::LLT<Eigen::Matrix<double, N, N>>(P).info() == Eigen::Success;
}

// `what` names the bearing: "first bearing" or "measurement".
inline Status CheckFiniteBearing(std::string_view estimator,
                                 const Bearing& bearing,
                                 std::string_view what) {
  if (std::isfinite(bearing.azimuth) && std::isfinite(bearing.elevation)) {
    return Status::Ok();
  }
  return Status::Error(FailureCode::kNonFinite,
                       fmt::format("{}: non-finite {}", estimator, what));
}

inline Status CheckRangeGuess(std::string_view estimator, double range_guess,
                              double min_range) {
  if (std::isfinite(range_guess) && range_guess >= min_range) {
    return Status::Ok();
  }
  if (!std::isfinite(range_guess)) {
    return Status::Error(FailureCode::kNonFinite,
                         fmt::format("{}: range guess {} m is not finite",
                                     estimator, FormatReal(range_guess)));
  }
  return Status::Error(
      FailureCode::kRangeBelowMinimum,
      fmt::format("{}: range guess {} m is below min_range {} m", estimator,
                  FormatReal(range_guess), FormatReal(min_range)));
}

// `when`: "after predict", "before update", "after update". NaN fails.
inline Status CheckRangeEstimate(std::string_view estimator, double range,
                                 double min_range, std::string_view when) {
  if (range >= min_range) return Status::Ok();
  return Status::Error(
      FailureCode::kRangeBelowMinimum,
      fmt::format("{}: range estimate {} m below min_range {} m {}", estimator,
                  FormatReal(range), FormatReal(min_range), when));
}

inline Status CheckReinitializationRange(std::string_view estimator,
                                         double range, double min_range) {
  if (range >= min_range) return Status::Ok();
  return Status::Error(
      FailureCode::kRangeBelowMinimum,
      fmt::format("{}: re-initialisation range {} m below min_range {} m",
                  estimator, FormatReal(range), FormatReal(min_range)));
}

inline Status NotInitialized(std::string_view estimator) {
  return Status::Error(FailureCode::kInvalidState,
                       fmt::format("{}: not initialized", estimator));
}

// `what`: "innovation covariance", "covariance ... after update", ...
inline Status NotPositiveDefinite(std::string_view estimator,
                                  std::string_view what) {
  return Status::Error(
      FailureCode::kNotPositiveDefinite,
      fmt::format("{}: {} not positive definite", estimator, what));
}

inline Status NonFinite(std::string_view estimator, std::string_view what) {
  return Status::Error(FailureCode::kNonFinite,
                       fmt::format("{}: non-finite {}", estimator, what));
}

// The checks of a moving state's restart (ReinitializeState): every input
// finite, the position at least min_range from the UAV.
inline Status CheckStateReinitialization(std::string_view estimator,
                                         const Eigen::Vector3d& uav_position,
                                         const Eigen::Vector3d& position,
                                         const Eigen::Vector3d& velocity,
                                         double min_range) {
  if (!position.allFinite() || !velocity.allFinite() ||
      !uav_position.allFinite()) {
    return NonFinite(estimator, "re-initialisation point");
  }
  return CheckReinitializationRange(estimator, (position - uav_position).norm(),
                                    min_range);
}

}  // namespace avoidlab
