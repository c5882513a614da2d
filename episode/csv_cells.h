#pragma once

// The cells of a vector in the CSV files of an episode (trace.csv, the
// bearing log): ",x,y,z" in shortest round-trip form, so a reader gets the
// very bits back.

#include <fmt/format.h>

#include <Eigen/Core>
#include <string>

#include "avoidlab/common/fields.h"

namespace avoidlab {

inline void AppendVectorCells(std::string& out, const Eigen::Vector3d& v) {
  out += fmt::format(",{},{},{}", FormatReal(v.x()), FormatReal(v.y()),
                     FormatReal(v.z()));
}

}  // namespace avoidlab
