#pragma once

// Options of the per-step track metrics (NEES, NIS, sigma bounds, the
// Cramér-Rao bound). Off for `mc` by default (runs.csv keeps its columns);
// `avoidlab compare` turns them on.

#include "avoidlab/common/fields.h"

namespace avoidlab {

struct MetricsOptions {
  bool enabled = false;
  // A track has diverged when its run failed, it froze after a failure,
  // or its final inertial position error exceeds this many of its own
  // reported sigma sqrt(trace P).
  double divergence_sigmas = 3.0;
  double tgo_bin = 0.5;   // s, width of the time-to-go bins
  double tgo_max = 40.0;  // s, time-to-go bins cover [0, tgo_max)

  void DescribeFields(FieldVisitor& v) {
    v.Boolean({"enabled",
               "Per-step track metrics: position error, NEES (inertial and "
               "native), NIS, sigma-bound fractions, the Cramér-Rao bound; "
               "adds their columns to runs.csv (compare turns it on)."},
              enabled);
    v.Real({"divergence_sigmas", Positive(), "",
            "A track diverged when its run failed, it froze after a failure, "
            "or its final position error exceeds this many of its reported "
            "sigma sqrt(trace P)."},
           divergence_sigmas);
    v.Real({"tgo_bin", Positive(), "s",
            "Width of the time-to-go bins of the per-step aggregates."},
           tgo_bin);
    v.Real({"tgo_max", Positive(), "s", "Time-to-go bins cover [0, tgo_max)."},
           tgo_max);
  }
};

}  // namespace avoidlab
