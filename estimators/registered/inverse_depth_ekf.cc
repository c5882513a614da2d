// inverse_depth_ekf: the EKF on (theta, phi, 1/r) (relative_ekf.h).

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/relative_ekf.h"

namespace avoidlab::builtin {

EstimatorRegistration InverseDepthEkfRegistration() {
  return {
      .name = "inverse_depth_ekf",
      .description =
          "EKF on (theta, phi, rho = 1/r) relative to the UAV: modified "
          "spherical / inverse-depth coordinates, eq 19 prior and Q mapped; "
          "propagator rk4 | cvode | discrete",
      .reads = {SharedBelief::kProcessNoise, SharedBelief::kRangePrior,
                SharedBelief::kAnglePrior, SharedBelief::kMeasurementNoise,
                SharedBelief::kPropagator},
      .native_components = {"theta [rad]", "phi [rad]", "rho [1/m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections&) -> std::unique_ptr<Estimator> {
        return std::make_unique<InverseDepthEkf>(shared);
      },
  };
}

}  // namespace avoidlab::builtin
