#include "avoidlab/stats/paired_statistics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numeric>
#include <stdexcept>

#include "avoidlab/stats/wilson.h"

namespace avoidlab {

namespace {

// Newcombe's phi: correlation of the two marginal indicators, with
// ad - bc > 0 shrunk by n/2 (and floored at 0).
double NewcombePhi(const PairedCounts& c) {
  const double a = static_cast<double>(c.both);
  const double b = static_cast<double>(c.only_baseline);
  const double cc = static_cast<double>(c.only_variant);
  const double d = static_cast<double>(c.neither);
  const double margins = (a + b) * (cc + d) * (a + cc) * (b + d);
  if (margins == 0.0) return 0.0;
  double cross = a * d - b * cc;
  if (cross > 0.0) cross = std::max(cross - 0.5 * (a + b + cc + d), 0.0);
  return cross / std::sqrt(margins);
}

}  // namespace

long long PairedCounts::n() const {
  return both + only_baseline + only_variant + neither;
}

PairedCounts CountPairs(const std::vector<bool>& baseline,
                        const std::vector<bool>& variant) {
  if (baseline.size() != variant.size()) {
    throw std::invalid_argument(
        "CountPairs: baseline and variant sizes differ");
  }
  PairedCounts counts;
  for (std::size_t i = 0; i < baseline.size(); ++i) {
    if (baseline[i] && variant[i]) {
      ++counts.both;
    } else if (baseline[i]) {
      ++counts.only_baseline;
    } else if (variant[i]) {
      ++counts.only_variant;
    } else {
      ++counts.neither;
    }
  }
  return counts;
}

PairedDifference NewcombePairedDifference(const PairedCounts& counts,
                                          double z) {
  if (counts.both < 0 || counts.only_baseline < 0 || counts.only_variant < 0 ||
      counts.neither < 0) {
    throw std::invalid_argument("NewcombePairedDifference: negative count");
  }
  if (counts.n() == 0) {
    throw std::invalid_argument("NewcombePairedDifference: no pairs");
  }
  if (!(z > 0.0) || !std::isfinite(z)) {
    throw std::invalid_argument("NewcombePairedDifference: z must be > 0");
  }
  const long long n = counts.n();
  const long long variant_successes = counts.both + counts.only_variant;
  const long long baseline_successes = counts.both + counts.only_baseline;
  const double p_variant = static_cast<double>(variant_successes) / n;
  const double p_baseline = static_cast<double>(baseline_successes) / n;
  const ScoreInterval w_variant = WilsonInterval(variant_successes, n, z);
  const ScoreInterval w_baseline = WilsonInterval(baseline_successes, n, z);
  const double phi = NewcombePhi(counts);

  // Square-and-add of the marginal distances, corrected for correlation.
  auto combine = [phi](double x, double y) {
    return std::sqrt(std::max(0.0, x * x + y * y - 2.0 * phi * (x * y)));
  };
  const double below =
      combine(p_variant - w_variant.lo, w_baseline.hi - p_baseline);
  const double above =
      combine(w_variant.hi - p_variant, p_baseline - w_baseline.lo);

  PairedDifference result;
  result.difference =
      static_cast<double>(counts.only_variant - counts.only_baseline) / n;
  result.lo = std::max(-1.0, result.difference - below);
  result.hi = std::min(1.0, result.difference + above);
  return result;
}

std::vector<double> HolmAdjust(const std::vector<double>& p_values) {
  for (double p : p_values) {
    if (!(p >= 0.0 && p <= 1.0)) {
      throw std::invalid_argument("HolmAdjust: p-value outside [0, 1]");
    }
  }
  const std::size_t m = p_values.size();
  std::vector<std::size_t> order(m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(
      order.begin(), order.end(),
      [&](std::size_t i, std::size_t j) { return p_values[i] < p_values[j]; });
  std::vector<double> adjusted(m);
  double running_max = 0.0;
  for (std::size_t rank = 0; rank < m; ++rank) {
    const std::size_t i = order[rank];
    const double scaled = p_values[i] * static_cast<double>(m - rank);
    running_max = std::max(running_max, std::min(1.0, scaled));
    adjusted[i] = running_max;
  }
  return adjusted;
}

}  // namespace avoidlab
