#pragma once

// The estimator registry: every estimator by name, for the config, the
// command line and the conformance tests.

#include <memory>
#include <span>
#include <string_view>

#include "estimators/estimator.h"
#include "estimators/estimator_options.h"

namespace avoidlab {

struct EstimatorInfo {
  EstimatorKind kind;
  std::string_view name;             // registry / config name
  std::string_view description;      // one line
  std::string_view options_section;  // its own [estimator.*] sub-section
};

std::span<const EstimatorInfo> RegisteredEstimators();

// A new estimator of `kind` with `options`; one per track.
std::unique_ptr<Estimator> MakeEstimator(EstimatorKind kind,
                                         const EstimatorOptions& options);

}  // namespace avoidlab
