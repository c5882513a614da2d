// cartesian_ekf: the EKF on the obstacle's Cartesian position
// (cartesian_ekf.h).

#include "avoidlab/estimators/cartesian_ekf.h"

#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab::builtin {

EstimatorRegistration CartesianEkfRegistration() {
  return {
      .name = "cartesian_ekf",
      .description =
          "EKF on the obstacle's Cartesian position (inertial or relative to "
          "the UAV) with the bearing measurement and its analytic Jacobian",
      .sections = {MakeOptionsSection<CartesianEkfOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .native_components = {"x [m]", "y [m]", "z [m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<CartesianEkf>(shared,
                                              own.Get<CartesianEkfOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
