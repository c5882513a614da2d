#pragma once

// The options of the recursive pseudo-linear estimator, its own config
// section [estimator.pseudo_linear]. DescribeFields is all avoidlab needs:
// --set, overlays, `avoidlab config --keys`, `avoidlab estimators`,
// `avoidlab tune --list` and the default tuning space read it.

#include <avoidlab/common/fields.h>

namespace pseudo_linear {

struct PseudoLinearOptions {
  // The prior of eq 19 (shared by every avoidlab estimator) enters as
  // prior_weight times its information: below 1 trusts the range guess
  // less, above 1 more.
  double prior_weight = 1.0;
  // Information older than this many seconds counts half (exponential
  // forgetting, for bearings weighted with an early, poor range estimate);
  // 0 keeps all of it, the exact model of a static obstacle.
  double half_life = 0.0;
  // Weight each equation with the instrumental variable of the bearing
  // predicted from the estimate (the instrumental-variable PLE) instead of
  // the measured one: the plain PLE's normal equations hold the measurement
  // noise squared, which pulls the estimate towards the UAV, fatally
  // when the bearings come from one point (the straight pre-run).
  bool instrumental_variables = true;

  void DescribeFields(avoidlab::FieldVisitor& v) {
    v.Real({"prior_weight", avoidlab::Positive(), "",
            "Weight of the eq 19 prior's information (1: as the other "
            "estimators use it).",
            avoidlab::SearchLog(0.01, 100.0)},
           prior_weight);
    v.Real({"half_life", avoidlab::NonNegative(), "s",
            "Half-life of the accumulated bearing information (0: no "
            "forgetting).",
            avoidlab::OnRequest(avoidlab::SearchLog(1.0, 1000.0))},
           half_life);
    v.Boolean({"instrumental_variables",
               "Instrumental-variable PLE (true) or the plain PLE, biased "
               "towards the UAV without parallax (false)."},
              instrumental_variables);
  }
};

}  // namespace pseudo_linear
