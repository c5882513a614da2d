// msc_ekf: the EKF in modified spherical coordinates of the object's motion
// relative to the UAV (msc_ekf.h).

#include "avoidlab/estimators/msc_ekf.h"

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration MscEkfRegistration() {
  return {
      .name = "msc_ekf",
      .description =
          "EKF in modified spherical coordinates (theta_dot, phi_dot, "
          "r_dot/r, theta, phi, 1/r) of the object's motion relative to the "
          "UAV (a moving state): the bearing measured directly, the "
          "observable components apart from 1/r, an exact constant-velocity "
          "prediction",
      .sections = {MakeOptionsSection<MovingObjectOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .state = EstimatedState::kPositionVelocity,
      .native_components = {"theta_dot [rad/s]", "phi_dot [rad/s]",
                            "r_dot/r [1/s]", "theta [rad]", "phi [rad]",
                            "1/r [1/m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<MscEkf>(shared, own.Get<MovingObjectOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
