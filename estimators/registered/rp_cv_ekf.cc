// rp_cv_ekf: a bank of constant-velocity EKFs, each on one range interval
// (range_parameterised_ekf.h over cv_ekf.h): the bank of rp_ekf for a
// moving object.

#include "avoidlab/estimators/moving_object_options.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/estimators/range_parameterised_ekf_options.h"

namespace avoidlab::builtin {

EstimatorRegistration RangeParameterisedCvEkfRegistration() {
  return {
      .name = "rp_cv_ekf",
      .description =
          "Range-parameterised bank of constant-velocity EKFs (a moving "
          "state): one per range interval, weighted by their innovations' "
          "likelihood, pruned and merged; the mixture's moments are the "
          "estimate",
      .sections = {MakeOptionsSection<RangeParameterisedEkfOptions>(),
                   MakeOptionsSection<MovingObjectOptions>()},
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .state = EstimatedState::kPositionVelocity,
      .native_components = {"x [m]", "y [m]", "z [m]", "v_x [m/s]", "v_y [m/s]",
                            "v_z [m/s]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<RangeParameterisedCvEkf>(
            shared, own.Get<RangeParameterisedEkfOptions>(),
            own.Get<MovingObjectOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
