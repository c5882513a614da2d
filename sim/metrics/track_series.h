#pragma once

// What the track metrics keep of one run: the per-step samples of every
// track (for the aggregates across runs) and the per-run named values (for
// runs.csv and the summaries).

#include <limits>
#include <string>
#include <vector>

namespace avoidlab {

struct NamedValue {
  std::string name;
  double value = std::numeric_limits<double>::quiet_NaN();
};
// One ordered list per run; every run of a study has the same names.
using RunMetrics = std::vector<NamedValue>;

// One step of one track. NaN where not available (no update this step for
// the NIS, a singular bound, a covariance that is not positive definite).
struct TrackSample {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double t = 0.0;
  bool closed_loop = false;  // after the pre-run
  // Inertial position error of the current estimate: its norm, the part
  // along the true line of sight, and the norm of the cross-range part [m].
  double error = kNaN, error_los = kNaN, error_cross = kNaN;
  double nees_inertial = kNaN, nees_native = kNaN, nis = kNaN;
  double reported_sigma = kNaN;  // sqrt(trace P), inertial [m]
  // The Cramér-Rao bound: trace [m^2] and the variance along the line of
  // sight [m^2].
  double crlb_trace = kNaN, crlb_range_variance = kNaN;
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
};

struct RunSeries {
  // samples[j]: object j (obstacles first, then the destination), in step
  // order, only the steps at which track j ran.
  std::vector<std::vector<TrackSample>> samples;
  // Per object, the time the time-to-go counts down to: the closest
  // approach of an obstacle, the end of the run for the destination.
  std::vector<double> reference_time;
};

}  // namespace avoidlab
