#include "avoidlab/estimators/propagator_factory.h"

#include "avoidlab/estimators/cvode_propagator.h"
#include "avoidlab/estimators/discrete_propagator.h"
#include "avoidlab/estimators/rk4_propagator.h"

namespace avoidlab {

std::unique_ptr<RelativePropagator> MakeRelativePropagator(
    const EstimatorBeliefs& options, RelativeCoordinates coordinates) {
  switch (options.propagator) {
    case PropagatorKind::kRk4:
      return std::make_unique<Rk4Propagator>(options.rk4_substeps, coordinates,
                                             options.rk4_covariance);
    case PropagatorKind::kCvode:
      // A construction failure comes back from the first Propagate.
      return std::make_unique<CvodePropagator>(options.cvode, coordinates);
    case PropagatorKind::kDiscrete:
      return std::make_unique<DiscretePropagator>(DiscreteScheme::kVanLoan,
                                                  coordinates);
  }
  return nullptr;
}

}  // namespace avoidlab
