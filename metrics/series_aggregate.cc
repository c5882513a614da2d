#include "avoidlab/metrics/series_aggregate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/not_a_number.h"
#include "avoidlab/stats/chi_square_band.h"

namespace avoidlab {
namespace {

double Median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(v.begin(),
                                          v.begin() + static_cast<long>(mid)));
}

double Mean(double sum, long long n) {
  return n > 0 ? sum / static_cast<double>(n) : kNaN;
}

// The two-sided 95 % interval of one chi-square(3) NEES.
const ChiSquareBand& NeesInterval() {
  static const ChiSquareBand band = AverageChiSquareBand(3, 1);
  return band;
}

}  // namespace

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double position = q * static_cast<double>(v.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, v.size() - 1);
  const double w = position - static_cast<double>(below);
  return (1.0 - w) * v[below] + w * v[above];
}

void SeriesCell::Add(const TrackSample& s) {
  if (!std::isfinite(s.error)) return;
  ++runs;
  sum_squared_error += s.error * s.error;
  if (std::isfinite(s.nees_inertial)) {
    sum_nees += s.nees_inertial;
    ++nees_count;
    nees_inside += NeesInterval().Contains(s.nees_inertial);
  }
  if (std::isfinite(s.nees_native)) {
    sum_nees_native += s.nees_native;
    ++native_count;
  }
  if (std::isfinite(s.nis)) sum_nis += s.nis, ++nis_count;
  if (std::isfinite(s.crlb_trace) && std::isfinite(s.crlb_range_variance)) {
    sum_crlb_trace += s.crlb_trace;
    sum_crlb_range_variance += s.crlb_range_variance;
    ++crlb_count;
  }
  if (std::isfinite(s.crlb_bearings_only_trace)) {
    sum_crlb_bearings_only_trace += s.crlb_bearings_only_trace;
    ++bearings_only_count;
  }
  if (std::isfinite(s.range_error_rel) && std::isfinite(s.range_by_updates) &&
      std::isfinite(s.range_prediction_excess)) {
    sum_range_error_rel += s.range_error_rel;
    sum_range_by_updates += s.range_by_updates;
    sum_range_prediction_excess += s.range_prediction_excess;
    ++range_count;
  }
  closed_loop = closed_loop || s.closed_loop;
}

double SeriesCell::Rmse() const {
  return runs > 0 ? std::sqrt(sum_squared_error / static_cast<double>(runs))
                  : kNaN;
}
double SeriesCell::Anees() const { return Mean(sum_nees, nees_count); }
double SeriesCell::AneesNative() const {
  return Mean(sum_nees_native, native_count);
}
double SeriesCell::Anis() const { return Mean(sum_nis, nis_count); }
double SeriesCell::RootMeanBound() const {
  return std::sqrt(Mean(sum_crlb_trace, crlb_count));
}
double SeriesCell::RootMeanRangeBound() const {
  return std::sqrt(Mean(sum_crlb_range_variance, crlb_count));
}
double SeriesCell::RootMeanBearingsOnlyBound() const {
  return std::sqrt(Mean(sum_crlb_bearings_only_trace, bearings_only_count));
}
double SeriesCell::NeesCoverage() const {
  return Mean(static_cast<double>(nees_inside), nees_count);
}
double SeriesCell::MeanRangeErrorRel() const {
  return Mean(sum_range_error_rel, range_count);
}
double SeriesCell::MeanRangeByUpdates() const {
  return Mean(sum_range_by_updates, range_count);
}
double SeriesCell::MeanRangePredictionExcess() const {
  return Mean(sum_range_prediction_excess, range_count);
}
double SeriesCell::RangeErrorRelQuantile(double q) const {
  return Quantile(range_error_rel_values, q);
}
double SeriesCell::BoundRatioQuantile(double q) const {
  return Quantile(bound_ratio_values, q);
}
long long SeriesCell::BoundRatiosAbove(double limit) const {
  return std::count_if(bound_ratio_values.begin(), bound_ratio_values.end(),
                       [limit](double r) { return r > limit; });
}

SeriesAggregate::SeriesAggregate(int objects, const Config& config)
    : by_time_(static_cast<std::size_t>(objects)),
      by_tgo_(static_cast<std::size_t>(objects)),
      dt_(config.sim.dt),
      tgo_bin_(config.metrics.tgo_bin),
      tgo_max_(config.metrics.tgo_max) {
  const auto bins = static_cast<std::size_t>(std::ceil(tgo_max_ / tgo_bin_));
  for (auto& cells : by_tgo_) cells.resize(bins);
}

void SeriesAggregate::Add(const RunSeries& series) {
  const std::size_t n = std::min(series.samples.size(), by_time_.size());
  for (std::size_t j = 0; j < n; ++j) {
    const double reference =
        j < series.reference_time.size() ? series.reference_time[j] : kNaN;
    // One sample per run in each time-to-go bin, the one nearest the bin's
    // centre (its label), so a bin's count is a number of runs and its
    // chi-square band holds.
    const auto& samples = series.samples[j];
    nearest_.assign(by_tgo_[j].size(), -1);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const TrackSample& s = samples[i];
      const auto k = static_cast<std::size_t>(std::llround(s.t / dt_));
      if (k >= by_time_[j].size()) by_time_[j].resize(k + 1);
      by_time_[j][k].Add(s);
      const double tgo = reference - s.t;
      if (!(tgo >= 0.0 && tgo < tgo_max_)) continue;
      const auto bin = static_cast<std::size_t>(tgo / tgo_bin_);
      if (bin >= nearest_.size()) continue;
      const double centre = (static_cast<double>(bin) + 0.5) * tgo_bin_;
      long long& best = nearest_[bin];
      if (best < 0 ||
          std::abs(tgo - centre) <
              std::abs(reference - samples[static_cast<std::size_t>(best)].t -
                       centre)) {
        best = static_cast<long long>(i);
      }
    }
    for (std::size_t bin = 0; bin < nearest_.size(); ++bin) {
      if (nearest_[bin] >= 0) {
        const TrackSample& s = samples[static_cast<std::size_t>(nearest_[bin])];
        SeriesCell& cell = by_tgo_[j][bin];
        cell.Add(s);
        if (std::isfinite(s.range_error_rel)) {
          cell.range_error_rel_values.push_back(s.range_error_rel);
        }
        const double ratio = s.error / std::sqrt(s.crlb_trace);
        if (std::isfinite(ratio)) cell.bound_ratio_values.push_back(ratio);
      }
    }
  }
}

ConsistencySummary SeriesAggregate::Consistency(int j) const {
  ConsistencySummary c;
  long long in_nees = 0, in_native = 0, in_nis = 0;
  long long n_nees = 0, n_native = 0, n_nis = 0;
  double sum_nees = 0.0, sum_native = 0.0, sum_nis = 0.0;
  std::vector<double> all_nees, all_native, all_nis;
  double sum_coverage = 0.0, min_coverage = kNaN;
  for (const SeriesCell& cell : by_time_[static_cast<std::size_t>(j)]) {
    if (!cell.closed_loop || cell.runs == 0) continue;
    ++c.steps;
    if (cell.nees_count > 0) {
      ++n_nees;
      sum_nees += cell.Anees();
      all_nees.push_back(cell.Anees());
      sum_coverage += cell.NeesCoverage();
      if (!(min_coverage <= cell.NeesCoverage())) {
        min_coverage = cell.NeesCoverage();
      }
      in_nees +=
          AverageChiSquareBand(3, cell.nees_count).Contains(cell.Anees());
    }
    if (cell.native_count > 0) {
      ++n_native;
      sum_native += cell.AneesNative();
      all_native.push_back(cell.AneesNative());
      in_native += AverageChiSquareBand(3, cell.native_count)
                       .Contains(cell.AneesNative());
    }
    if (cell.nis_count > 0) {
      ++n_nis;
      sum_nis += cell.Anis();
      all_nis.push_back(cell.Anis());
      in_nis += AverageChiSquareBand(2, cell.nis_count).Contains(cell.Anis());
    }
  }
  c.anees_in_band = Mean(static_cast<double>(in_nees), n_nees);
  c.anees_native_in_band = Mean(static_cast<double>(in_native), n_native);
  c.anis_in_band = Mean(static_cast<double>(in_nis), n_nis);
  c.mean_anees = Mean(sum_nees, n_nees);
  c.mean_anees_native = Mean(sum_native, n_native);
  c.mean_anis = Mean(sum_nis, n_nis);
  c.median_anees = Median(std::move(all_nees));
  c.median_anees_native = Median(std::move(all_native));
  c.median_anis = Median(std::move(all_nis));
  c.mean_nees_coverage = Mean(sum_coverage, n_nees);
  c.min_nees_coverage = min_coverage;
  return c;
}

std::string ObjectLabel(int j, int objects) {
  return j == objects - 1 ? std::string("destination")
                          : fmt::format("obstacle{}", j + 1);
}

nlohmann::json ConsistencyToJson(const SeriesAggregate& aggregate) {
  nlohmann::json j = nlohmann::json::object();
  for (int o = 0; o < aggregate.objects(); ++o) {
    const ConsistencySummary c = aggregate.Consistency(o);
    auto num = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    j[ObjectLabel(o, aggregate.objects())] = {
        {"post_prerun_steps", c.steps},
        {"anees_in_band_fraction", num(c.anees_in_band)},
        {"anees_native_in_band_fraction", num(c.anees_native_in_band)},
        {"anis_in_band_fraction", num(c.anis_in_band)},
        {"mean_anees", num(c.mean_anees)},
        {"mean_anees_native", num(c.mean_anees_native)},
        {"mean_anis", num(c.mean_anis)},
        {"median_anees", num(c.median_anees)},
        {"median_anees_native", num(c.median_anees_native)},
        {"median_anis", num(c.median_anis)},
        {"mean_nees_coverage", num(c.mean_nees_coverage)},
        {"min_nees_coverage", num(c.min_nees_coverage)}};
  }
  return j;
}

}  // namespace avoidlab
