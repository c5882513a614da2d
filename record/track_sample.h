#pragma once

// One step of one track, as the track metrics sample it, and a run's
// series of them (for the per-step aggregates across runs). The fields are
// listed once, by ForEachSampleField, which the binary codec uses.

#include <limits>
#include <vector>

#include "avoidlab/common/not_a_number.h"

namespace avoidlab {

// NaN where not available (no update this step for the NIS, a singular
// bound, a covariance that is not positive definite).
struct TrackSample {
  double t = 0.0;
  bool closed_loop = false;  // after the pre-run
  // Inertial position error of the current estimate: its norm, the part
  // along the true line of sight, and the norm of the cross-range part [m].
  double error = kNaN, error_los = kNaN, error_cross = kNaN;
  double nees_inertial = kNaN, nees_native = kNaN, nis = kNaN;
  double reported_sigma = kNaN;  // sqrt(trace P), inertial [m]
  // The Cramér-Rao bound with the range guess's information: trace [m^2]
  // and the variance along the line of sight [m^2]; the bearings-only bound
  // (no prior): trace [m^2], NaN until the bearings alone make it finite.
  double crlb_trace = kNaN, crlb_range_variance = kNaN;
  double crlb_bearings_only_trace = kNaN;
  // |native error_i| / sqrt(P_ii), per native component.
  double sigma_ratio[3] = {kNaN, kNaN, kNaN};
  // The range-bias diagnostic (docs/estimators.md): the signed relative
  // range error (r_hat - r) / r, and how the range estimate moved since the
  // track's first sample, split by cause [m]: the measurement updates, and
  // the predictions minus the true range change (the model's own error),
  // and the Step 5 re-initialisation. With the error at the first sample
  // they add up to r_hat - r.
  double range_error = kNaN;  // r_hat - r [m]
  double range_error_rel = kNaN;
  double range_by_updates = kNaN, range_prediction_excess = kNaN;
  double range_by_reinitialization = kNaN;
  // An obstacle's motion as the track sees it (closest_approach_prediction.h):
  // |v_hat - v| [m/s] (a still-object track's v_hat is 0), and the closest
  // point of approach predicted from the estimate minus the one predicted
  // from the truth: miss distance [m] and time [s], and the miss error's
  // square over its variance under the track's 6x6 covariance.
  double velocity_error = kNaN;
  double cpa_miss_error = kNaN, cpa_time_error = kNaN, cpa_miss_nees = kNaN;
};

// Calls `real(double&)` for every real field and `flag(bool&)` for
// closed_loop, in one fixed order. A new field goes here (the static_assert
// below counts them).
template <class Sample, class Real, class Flag>
void ForEachSampleField(Sample& s, Real&& real, Flag&& flag) {
  real(s.t);
  flag(s.closed_loop);
  for (auto* v : {&s.error,
                  &s.error_los,
                  &s.error_cross,
                  &s.nees_inertial,
                  &s.nees_native,
                  &s.nis,
                  &s.reported_sigma,
                  &s.crlb_trace,
                  &s.crlb_range_variance,
                  &s.crlb_bearings_only_trace,
                  &s.sigma_ratio[0],
                  &s.sigma_ratio[1],
                  &s.sigma_ratio[2],
                  &s.range_error,
                  &s.range_error_rel,
                  &s.range_by_updates,
                  &s.range_prediction_excess,
                  &s.range_by_reinitialization,
                  &s.velocity_error,
                  &s.cpa_miss_error,
                  &s.cpa_time_error,
                  &s.cpa_miss_nees}) {
    real(*v);
  }
}
inline constexpr int kSampleRealFields = 23;
static_assert(sizeof(TrackSample) == (kSampleRealFields + 1) * sizeof(double),
              "a new TrackSample field must be listed in ForEachSampleField");

struct RunSeries {
  // samples[j]: object j (obstacles first, then the destination), in step
  // order, only the steps at which track j ran.
  std::vector<std::vector<TrackSample>> samples;
  // Per object, the time the time-to-go counts down to: the closest
  // approach of an obstacle, the end of the run for the destination.
  std::vector<double> reference_time;
};

}  // namespace avoidlab
