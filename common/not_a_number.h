#pragma once

// The quiet NaN that marks a value that does not exist (an empty cell, a
// metric without samples). One definition, so no file declares its own.

#include <limits>

namespace avoidlab {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace avoidlab
