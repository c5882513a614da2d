#pragma once

// Per-step aggregates across the runs of a study, streamed: each run's
// series is folded in (in run order, so sums are bit-identical on any
// thread count) and then released, so memory grows with the number of
// time steps, not runs x steps. Cells by time since the start of the run
// (one per simulation step) and by time to go (bins of metrics.tgo_bin).

#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/record/track_sample.h"

namespace avoidlab {

struct SeriesCell {
  long long runs = 0;  // samples (one per run) in the cell
  double sum_squared_error = 0.0;
  long long nees_count = 0, native_count = 0, nis_count = 0, crlb_count = 0;
  double sum_nees = 0.0, sum_nees_native = 0.0, sum_nis = 0.0;
  double sum_crlb_trace = 0.0, sum_crlb_range_variance = 0.0;
  long long bearings_only_count = 0;
  double sum_crlb_bearings_only_trace = 0.0;
  // Samples whose NEES lies inside the 95 % chi-square(3) interval of one
  // NEES (out of nees_count).
  long long nees_inside = 0;
  // The range-bias diagnostic (TrackSample): sums over the samples with a
  // finite split.
  long long range_count = 0;
  double sum_range_error_rel = 0.0, sum_range_by_updates = 0.0;
  double sum_range_prediction_excess = 0.0;
  bool closed_loop = false;  // some sample is after its pre-run
  // Time-to-go cells only: each run's (r_hat - r) / r, for its quantiles
  // (runs x bins x objects values; the per-step cells keep none).
  std::vector<double> range_error_rel_values;
  // Time-to-go cells only: each run's error / sqrt(trace CRLB).
  std::vector<double> bound_ratio_values;

  void Add(const TrackSample& s);
  double Rmse() const;
  double Anees() const;
  double AneesNative() const;
  double Anis() const;
  double RootMeanBound() const;       // sqrt(mean trace CRLB) [m]
  double RootMeanRangeBound() const;  // sqrt(mean LOS variance bound) [m]
  // sqrt(mean trace) of the bearings-only bound over the samples that have
  // one [m].
  double RootMeanBearingsOnlyBound() const;
  // The share of runs whose NEES lies inside its 95 % interval.
  double NeesCoverage() const;
  double MeanRangeErrorRel() const;          // mean (r_hat - r) / r
  double MeanRangeByUpdates() const;         // [m]
  double MeanRangePredictionExcess() const;  // [m]
  // Quantile q in [0, 1] of range_error_rel_values (linear between order
  // statistics), NaN without values.
  double RangeErrorRelQuantile(double q) const;
  // The same for bound_ratio_values, and how many of them exceed `limit`.
  double BoundRatioQuantile(double q) const;
  long long BoundRatiosAbove(double limit) const;
};

// Quantile q in [0, 1] of `values` (linear between order statistics), NaN
// when empty.
double Quantile(std::vector<double> values, double q);

// The consistency verdict of one track class over the post-pre-run steps:
// the fraction of time steps whose ANEES (ANIS) lies inside the two-sided
// 95 % chi-square band for that step's number of runs.
struct ConsistencySummary {
  long long steps = 0;  // post-pre-run time steps with samples
  double anees_in_band = 0.0, anees_native_in_band = 0.0, anis_in_band = 0.0;
  double mean_anees = 0.0, mean_anees_native = 0.0, mean_anis = 0.0;
  // Medians over the same steps: a few steps with a nearly singular P can
  // make the mean astronomically large.
  double median_anees = 0.0, median_anees_native = 0.0, median_anis = 0.0;
  // Per step, the share of runs whose own NEES lies inside the 95 %
  // chi-square(3) interval of one NEES (a consistent filter: about 95 %):
  // its mean over the post-pre-run steps and the lowest step's.
  double mean_nees_coverage = 0.0, min_nees_coverage = 0.0;
};

class SeriesAggregate {
 public:
  SeriesAggregate(int objects, const Config& config);

  // Folds one run in. Call in run order for bit-identical sums.
  void Add(const RunSeries& series);

  int objects() const { return static_cast<int>(by_time_.size()); }
  const std::vector<SeriesCell>& by_time(int j) const { return by_time_[j]; }
  const std::vector<SeriesCell>& by_tgo(int j) const { return by_tgo_[j]; }
  double dt() const { return dt_; }
  double tgo_bin() const { return tgo_bin_; }
  ConsistencySummary Consistency(int j) const;

 private:
  std::vector<std::vector<SeriesCell>> by_time_, by_tgo_;
  std::vector<long long> nearest_;  // per bin, scratch of Add
  double dt_, tgo_bin_, tgo_max_;
};

// "obstacle1", "obstacle2", "destination".
std::string ObjectLabel(int j, int objects);

// The series as tables: metrics/series_table.h.
nlohmann::json ConsistencyToJson(const SeriesAggregate& aggregate);

}  // namespace avoidlab
