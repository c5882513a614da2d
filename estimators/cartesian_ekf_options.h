#pragma once

// Options of the Cartesian EKF ([estimator.cartesian]).

#include "common/fields.h"

namespace avoidlab {

struct CartesianEkfOptions {
  void DescribeFields(FieldVisitor& /*v*/) {}
};

}  // namespace avoidlab
