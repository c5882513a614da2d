// cv_ekf: the EKF on the object's inertial position and velocity
// (cv_ekf.h), built from the motion and bearing models.

#include "avoidlab/estimators/cv_ekf.h"

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration CvEkfRegistration() {
  return {
      .name = "cv_ekf",
      .description =
          "EKF on the object's inertial position and velocity (a moving "
          "state) with a constant or nearly constant velocity motion model "
          "and the bearing model",
      .sections = {MakeOptionsSection<MovingObjectOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .state = EstimatedState::kPositionVelocity,
      .native_components = {"x [m]", "y [m]", "z [m]", "v_x [m/s]", "v_y [m/s]",
                            "v_z [m/s]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<CvEkf>(shared, own.Get<MovingObjectOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
