#pragma once

// Options of the iterated spherical EKF ([estimator.iterated]): the
// Gauss-Newton iterations of its measurement update (docs/estimators.md).

#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

struct IteratedEkfOptions {
  // Its section, [estimator.iterated] (options_section.h).
  static constexpr std::string_view kSection = "iterated";
  static constexpr std::string_view kSectionDoc =
      "Iterated spherical EKF: the Gauss-Newton iterations of its update.";

  // Gauss-Newton steps per update at most (1 = the plain EKF update).
  int max_iterations = 5;
  // Stop when a step changes the range by less than this fraction of it.
  double range_tolerance = 1e-9;

  void DescribeFields(FieldVisitor& v) {
    IntegerMember(v,
                  {"max_iterations", 1, 100,
                   "Gauss-Newton steps per measurement update at most (the "
                   "step limit; 1 = the plain EKF update)."},
                  max_iterations);
    v.Real({"range_tolerance", Open(0.0, 1.0), "",
            "Stop iterating when a step changes the range estimate by less "
            "than this fraction of it."},
           range_tolerance);
  }
};

}  // namespace avoidlab
