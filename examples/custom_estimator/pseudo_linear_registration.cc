#include "pseudo_linear_registration.h"

#include <memory>

#include "pseudo_linear_estimator.h"
#include "pseudo_linear_options.h"

namespace pseudo_linear {

avoidlab::EstimatorRegistration PseudoLinearRegistration() {
  return {
      .name = "pseudo_linear",
      .description =
          "Recursive pseudo-linear (bearing-only least squares) estimator of "
          "the inertial position in information form, eq 19 prior, optional "
          "forgetting (examples/custom_estimator)",
      .sections = {avoidlab::MakeOptionsSection<PseudoLinearOptions>(
          "pseudo_linear",
          "The example plug-in: recursive pseudo-linear "
          "estimator.")},
      // P0 of eq 19 at the first bearing and the R_k of eq 16-17; no Q.
      .reads = {avoidlab::SharedBelief::kRangePrior,
                avoidlab::SharedBelief::kAnglePrior,
                avoidlab::SharedBelief::kMeasurementNoise},
      .native_components = {"x [m]", "y [m]", "z [m]"},
      .make = [](const avoidlab::EstimatorBeliefs& shared,
                 const avoidlab::EstimatorSections& own)
          -> std::unique_ptr<avoidlab::Estimator> {
        return std::make_unique<PseudoLinearEstimator>(
            shared, own.Get<PseudoLinearOptions>());
      },
      // Fixed-size state (a 3x3 information matrix): no memory per bearing.
      .memory = {},
  };
}

}  // namespace pseudo_linear
