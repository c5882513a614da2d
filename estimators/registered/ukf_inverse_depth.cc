// ukf_inverse_depth: the unscented filter on (theta, phi, 1/r)
// (unscented_kf.h).

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/unscented_kf.h"

namespace avoidlab::builtin {

EstimatorRegistration InverseDepthUkfRegistration() {
  return {
      .name = "ukf_inverse_depth",
      .description =
          "Unscented Kalman filter on (theta, phi, rho = 1/r) relative to the "
          "UAV: sigma points through the inverse-depth dynamics (RK4)",
      .sections = {MakeOptionsSection<UkfOptions>()},
      .reads = {SharedBelief::kProcessNoise, SharedBelief::kRangePrior,
                SharedBelief::kAnglePrior, SharedBelief::kMeasurementNoise,
                SharedBelief::kPropagator},
      .native_components = {"theta [rad]", "phi [rad]", "rho [1/m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<InverseDepthUkf>(shared, own.Get<UkfOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
