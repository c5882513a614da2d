// rp_ekf: a bank of inertial Cartesian EKFs, each on one range interval
// (range_parameterised_ekf.h).

#include "avoidlab/estimators/cartesian_ekf_options.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/estimators/range_parameterised_ekf_options.h"

namespace avoidlab::builtin {

EstimatorRegistration RangeParameterisedEkfRegistration() {
  return {
      .name = "rp_ekf",
      .description =
          "Range-parameterised bank of inertial Cartesian EKFs (Peach 1995): "
          "one per range interval, weighted by their innovations' "
          "likelihood, pruned and merged; the mixture's moments are the "
          "estimate",
      .sections = {MakeOptionsSection<RangeParameterisedEkfOptions>(),
                   MakeOptionsSection<CartesianEkfOptions>()},
      // The range prior spreads the components (each component's own range
      // variance comes from the interval, estimator.rp_ekf).
      .reads = {SharedBelief::kRangePrior, SharedBelief::kAnglePrior,
                SharedBelief::kMeasurementNoise},
      .native_components = {"x [m]", "y [m]", "z [m]"},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        return std::make_unique<RangeParameterisedEkf>(
            shared, own.Get<RangeParameterisedEkfOptions>(),
            own.Get<CartesianEkfOptions>());
      },
  };
}

}  // namespace avoidlab::builtin
