// spherical_ekf: the paper's filter (relative_ekf.h).

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/relative_ekf.h"

namespace avoidlab::builtin {

EstimatorRegistration SphericalEkfRegistration() {
  return {
      .name = "spherical_ekf",
      .description =
          "The paper's EKF on (r, theta, phi) relative to the UAV (eq 18-30); "
          "propagator rk4 | cvode | discrete",
      .reads = {SharedBelief::kProcessNoise, SharedBelief::kRangePrior,
                SharedBelief::kAnglePrior, SharedBelief::kMeasurementNoise,
                SharedBelief::kPropagator},
      .native_components = {"r [m]", "theta [rad]", "phi [rad]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections&) -> std::unique_ptr<Estimator> {
        return std::make_unique<SphericalEkf>(shared);
      },
  };
}

}  // namespace avoidlab::builtin
