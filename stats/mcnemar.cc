#include "avoidlab/stats/mcnemar.h"

#include <algorithm>
#include <boost/math/distributions/binomial.hpp>
#include <stdexcept>

namespace avoidlab {

double ExactMcNemarPValue(long long only_before, long long only_after) {
  const long long n = only_before + only_after;
  if (n == 0) return 1.0;
  const boost::math::binomial_distribution<double> binomial(
      static_cast<double>(n), 0.5);
  const double tail = boost::math::cdf(
      binomial, static_cast<double>(std::min(only_before, only_after)));
  return std::min(1.0, 2.0 * tail);
}

McNemarResult ExactMcNemar(const std::vector<bool>& before,
                           const std::vector<bool>& after) {
  if (before.size() != after.size()) {
    throw std::invalid_argument("ExactMcNemar: unpaired samples");
  }
  McNemarResult r;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before[i] && !after[i]) ++r.only_before;
    if (after[i] && !before[i]) ++r.only_after;
  }
  r.p_value = ExactMcNemarPValue(r.only_before, r.only_after);
  return r;
}

}  // namespace avoidlab
