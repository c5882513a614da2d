#include "avoidlab/stats/distribution.h"

#include <algorithm>
#include <cmath>

namespace avoidlab {

Distribution Describe(std::vector<double> values) {
  std::erase_if(values, [](double v) { return !std::isfinite(v); });
  Distribution d;
  if (values.empty()) {
    d.min = d.p05 = d.p25 = d.median = d.p75 = d.p95 = d.max = d.mean =
        std::nan("");
    return d;
  }
  std::sort(values.begin(), values.end());
  auto quantile = [&](double q) {
    const double pos = q * (values.size() - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    const double frac = pos - i;
    return i + 1 < values.size()
               ? values[i] * (1.0 - frac) + values[i + 1] * frac
               : values[i];
  };
  d.min = values.front();
  d.max = values.back();
  d.p05 = quantile(0.05);
  d.p25 = quantile(0.25);
  d.median = quantile(0.5);
  d.p75 = quantile(0.75);
  d.p95 = quantile(0.95);
  double sum = 0.0;
  for (double v : values) sum += v;
  d.mean = sum / values.size();
  return d;
}

}  // namespace avoidlab
