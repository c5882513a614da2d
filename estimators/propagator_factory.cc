#include "estimators/propagator_factory.h"

#include "estimators/rk4_propagator.h"

namespace avoidlab {

std::unique_ptr<SphericalPropagator> MakeSphericalPropagator(
    const EstimatorOptions& options) {
  switch (options.propagator) {
    case PropagatorKind::kRk4:
      return std::make_unique<Rk4Propagator>(options.rk4_substeps);
    case PropagatorKind::kCvode:
    case PropagatorKind::kDiscrete:
      return nullptr;  // not built yet
  }
  return nullptr;
}

}  // namespace avoidlab
