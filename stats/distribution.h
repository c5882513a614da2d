#pragma once

// The shape of a sample: min, 5/25/50/75/95 % quantiles (linear between
// order statistics), max and mean of its finite values.

#include <vector>

namespace avoidlab {

struct Distribution {
  double min = 0, p05 = 0, p25 = 0, median = 0, p75 = 0, p95 = 0, max = 0;
  double mean = 0;
};

// NaN everywhere when no value is finite.
Distribution Describe(std::vector<double> values);

}  // namespace avoidlab
