// iterated_ekf: the spherical EKF with a Gauss-Newton update
// (relative_ekf.h).

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/iterated_ekf_options.h"
#include "avoidlab/estimators/relative_ekf.h"

namespace avoidlab::builtin {

EstimatorRegistration IteratedEkfRegistration() {
  return {
      .name = "iterated_ekf",
      .description =
          "The spherical EKF with Gauss-Newton iterations in the measurement "
          "update (R_k re-evaluated at each iterate); propagator rk4 | cvode "
          "| discrete",
      .sections = {MakeOptionsSection<IteratedEkfOptions>()},
      .reads = {SharedBelief::kProcessNoise, SharedBelief::kRangePrior,
                SharedBelief::kAnglePrior, SharedBelief::kMeasurementNoise,
                SharedBelief::kPropagator},
      .native_components = {"r [m]", "theta [rad]", "phi [rad]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<IteratedEkf>(shared,
                                             own.Get<IteratedEkfOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
