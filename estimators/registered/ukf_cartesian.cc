// ukf_cartesian: the unscented filter on the Cartesian position
// (unscented_kf.h).

#include "avoidlab/estimators/cartesian_ekf_options.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/unscented_kf.h"

namespace avoidlab::builtin {

EstimatorRegistration CartesianUkfRegistration() {
  return {
      .name = "ukf_cartesian",
      .description =
          "Unscented Kalman filter on the Cartesian position (frame and "
          "q_position of estimator.cartesian) with the bearing measurement "
          "through the sigma points",
      .sections = {MakeOptionsSection<UkfOptions>(),
                   MakeOptionsSection<CartesianEkfOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .native_components = {"x [m]", "y [m]", "z [m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<CartesianUkf>(shared, own.Get<UkfOptions>(),
                                              own.Get<CartesianEkfOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
