#pragma once

// Options of the batch Ceres smoother ([estimator.smoother]).

#include "common/fields.h"

namespace avoidlab {

struct BatchSmootherOptions {
  void DescribeFields(FieldVisitor& /*v*/) {}
};

}  // namespace avoidlab
