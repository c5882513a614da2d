#include "avoidlab/stats/wilson.h"

#include <algorithm>
#include <cmath>

namespace avoidlab {

ScoreInterval WilsonInterval(long long successes, long long trials, double z) {
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half =
      z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Proportion WilsonProportion(long long successes, long long trials) {
  Proportion p;
  p.successes = successes;
  p.trials = trials;
  if (trials == 0) return p;
  const ScoreInterval w = WilsonInterval(successes, trials);
  p.percent =
      100.0 * (static_cast<double>(successes) / static_cast<double>(trials));
  p.lo = 100.0 * w.lo;
  p.hi = 100.0 * w.hi;
  return p;
}

}  // namespace avoidlab
