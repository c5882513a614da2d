// cv_ukf: the unscented Kalman filter on the object's inertial position and
// velocity (cv_ukf.h), built from the motion and bearing models.

#include "avoidlab/estimators/cv_ukf.h"

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration CvUkfRegistration() {
  return {
      .name = "cv_ukf",
      .description =
          "UKF on the object's inertial position and velocity (a moving "
          "state): the motion model's prediction in closed form, the "
          "bearing model through 13 sigma points",
      .sections = {MakeOptionsSection<UkfOptions>(),
                   MakeOptionsSection<MovingObjectOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .state = EstimatedState::kPositionVelocity,
      .native_components = {"x [m]", "y [m]", "z [m]", "v_x [m/s]", "v_y [m/s]",
                            "v_z [m/s]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<CvUkf>(shared, own.Get<UkfOptions>(),
                                       own.Get<MovingObjectOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
