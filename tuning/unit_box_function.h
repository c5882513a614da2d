#pragma once

// What every search minimises: a function of a point of the unit box
// [0, 1]^n that may ask to end the search after it.

#include <functional>
#include <vector>

namespace avoidlab {

// f(x, stop): the value at x; set stop = true to end the search after it.
using UnitBoxFunction =
    std::function<double(const std::vector<double>& x, bool& stop)>;

}  // namespace avoidlab
