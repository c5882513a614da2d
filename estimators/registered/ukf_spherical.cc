// ukf_spherical: the unscented filter on (r, theta, phi) (unscented_kf.h).

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/unscented_kf.h"

namespace avoidlab::builtin {

EstimatorRegistration SphericalUkfRegistration() {
  return {
      .name = "ukf_spherical",
      .description =
          "Unscented Kalman filter on (r, theta, phi) relative to the UAV: "
          "sigma points through eq 11 (RK4), angle-aware means, eq 30 Q",
      .sections = {MakeOptionsSection<UkfOptions>()},
      .reads = {SharedBelief::kProcessNoise, SharedBelief::kRangePrior,
                SharedBelief::kAnglePrior, SharedBelief::kMeasurementNoise,
                SharedBelief::kPropagator},
      .native_components = {"r [m]", "theta [rad]", "phi [rad]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<SphericalUkf>(shared, own.Get<UkfOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
