#pragma once

// Points of the Halton low-discrepancy sequence in the unit box, for the
// start points of a multi-start search: point i (i >= 1) has coordinate d
// equal to the radical inverse of i in the d-th prime base.

#include <vector>

namespace avoidlab {

std::vector<double> HaltonPoint(long long index, int dimensions);

}  // namespace avoidlab
