#pragma once

// Options of the CVODE propagator of the spherical EKF ([estimator.cvode]).

#include "common/fields.h"

namespace avoidlab {

struct CvodeOptions {
  void DescribeFields(FieldVisitor& /*v*/) {}
};

}  // namespace avoidlab
