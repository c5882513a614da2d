#pragma once

// Options of the range-parameterised EKF bank ([estimator.rp_ekf],
// range_parameterised_ekf.h): how many Cartesian EKFs share the range
// interval, the ratio of each component's interval, and the weight below
// which a component is dropped. The components' own process noise is
// estimator.cartesian.q_position (cartesian_ekf_options.h).

#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

struct RangeParameterisedEkfOptions {
  // Its section, [estimator.rp_ekf] (options_section.h).
  static constexpr std::string_view kSection = "rp_ekf";
  static constexpr std::string_view kSectionDoc =
      "Range-parameterised EKF bank (rp_ekf): the number of components, "
      "their interval ratio and the pruning weight.";
  // The most components a bank holds (the upper bound of `components`).
  static constexpr int kMaxComponents = 32;

  // N: components, at the geometric centres of N adjacent range intervals.
  int components = 8;
  // rho: each interval's upper end over its lower end (Peach 1995).
  double interval_ratio = 1.5;
  // A component whose weight falls below this after an update is dropped.
  double prune_weight = 1e-3;

  void DescribeFields(FieldVisitor& v) {
    IntegerMember(v,
                  {"components", 1, kMaxComponents,
                   "N: Cartesian EKFs in the bank, started at the geometric "
                   "centres r_i = g rho^(i - (N-1)/2) of N adjacent range "
                   "intervals around the range guess g (1 = one Cartesian "
                   "EKF with its range spread of one interval).",
                   OnRequest(SearchLinear(1, 16))},
                  components);
    v.Real({"interval_ratio", OpenClosed(1.0, 10.0), "",
            "rho: upper over lower end of each component's range interval; "
            "a component's range sigma is 2 (rho - 1) / (sqrt(12) (rho + 1)) "
            "of its range (Peach 1995).",
            SearchLog(1.1, 4.0)},
           interval_ratio);
    v.Real({"prune_weight",
            {0.0, 0.5, false, true},
            "",
            "After each update, components whose weight is below this are "
            "dropped (the heaviest is always kept) and the weights "
            "renormalised.",
            SearchLog(1e-6, 0.1)},
           prune_weight);
  }
  Status Validate() const {
    return CheckOptionFields(*this, "estimator.rp_ekf");
  }
};

}  // namespace avoidlab
