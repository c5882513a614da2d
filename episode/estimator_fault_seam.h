#pragma once

// A test seam, not a config key: tests install a wrapper around every
// estimator a track bank creates (run index and object index given), to
// inject faults at a chosen step of a chosen run: an estimator that turns
// NaN, throws, or reports a solver failure. The Monte Carlo layer must
// contain each (tests/study/fault_injection_test.cc).

#include <cstdint>
#include <functional>
#include <memory>

#include "avoidlab/estimators/estimator.h"

namespace avoidlab {

using EstimatorWrapper = std::function<std::unique_ptr<Estimator>(
    std::unique_ptr<Estimator> inner, std::uint64_t run, int object)>;

// Empty: no wrapper (the default). Not thread-safe to change while a
// study runs.
void SetEstimatorWrapperForTesting(EstimatorWrapper wrapper);
const EstimatorWrapper& EstimatorWrapperForTesting();

}  // namespace avoidlab
