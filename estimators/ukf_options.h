#pragma once

// Options of the unscented Kalman filters ([estimator.ukf]): the scaled
// unscented transform's alpha, beta, kappa (docs/estimators.md). With n = 3
// states, lambda = alpha^2 (n + kappa) - n; the 2n + 1 sigma points sit at
// the mean and at +-sqrt(n + lambda) times the columns of the Cholesky
// factor of P.

#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

struct UkfOptions {
  // Its section, [estimator.ukf] (options_section.h).
  static constexpr std::string_view kSection = "ukf";
  static constexpr std::string_view kSectionDoc =
      "Unscented Kalman filters: the scaled unscented transform.";

  // Spread of the sigma points around the mean. With kappa = 0, alpha = 1
  // puts them at +-sqrt(3) sigma (Julier's n + kappa = 3 for a Gaussian)
  // with a zero mean weight at the centre; alpha < 1 pulls them in and
  // makes the centre's mean weight negative.
  double alpha = 1.0;
  // Prior knowledge of the distribution: 2 is optimal for a Gaussian (it
  // adds the fourth-moment term to the centre's covariance weight).
  double beta = 2.0;
  // Secondary scaling; n + kappa = 3 with kappa = 0.
  double kappa = 0.0;

  void DescribeFields(FieldVisitor& v) {
    v.Real({"alpha", OpenClosed(0.0, 1.0), "",
            "Spread of the sigma points, lambda = alpha^2 (3 + kappa) - 3 "
            "(1: at +-sqrt(3 + kappa) sigma).",
            SearchLinear(0.1, 1.0)},
           alpha);
    v.Real({"beta", Closed(0.0, 10.0), "",
            "Weight of the centre point in the covariance, W0c = W0m + 1 - "
            "alpha^2 + beta (2 is optimal for a Gaussian).",
            SearchLinear(0.0, 4.0)},
           beta);
    v.Real({"kappa", Closed(0.0, 10.0), "",
            "Secondary scaling of the sigma-point spread (0: n + kappa = 3)."},
           kappa);
  }
};

}  // namespace avoidlab
