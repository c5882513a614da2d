#include "avoidlab/episode/estimator_fault_seam.h"

namespace avoidlab {
namespace {

EstimatorWrapper& Wrapper() {
  static EstimatorWrapper wrapper;
  return wrapper;
}

}  // namespace

void SetEstimatorWrapperForTesting(EstimatorWrapper wrapper) {
  Wrapper() = std::move(wrapper);
}

const EstimatorWrapper& EstimatorWrapperForTesting() { return Wrapper(); }

}  // namespace avoidlab
