#pragma once

// The parameter space of a tuning study: the searched fields of the config,
// each with finite bounds, a linear or log scale and real or integer values.
// The components declare what is tunable (common/fields.h); this reads the
// declarations through the config's field description, so it knows no
// concrete estimator. The search runs in the unit box [0, 1]^n.

#include <span>
#include <string>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"

namespace avoidlab {

struct Parameter {
  std::string key;  // "estimator.q_range"
  bool integer = false;
  double lo = 0.0;  // search bounds (physical)
  double hi = 0.0;
  SearchScale scale = SearchScale::kLinear;
  double start = 0.0;  // the config's value
  std::string unit;
  std::string doc;

  // [lo, hi] -> [0, 1] (clamped); log scale maps log(x) linearly.
  double ToUnit(double physical) const;
  // [0, 1] -> [lo, hi]; exact at both ends and at the start's image;
  // integers rounded to the nearest whole number.
  double ToPhysical(double unit) const;
  std::string BoundsText() const;  // "log [1e-08, 0.1]"
};

class ParameterSpace {
 public:
  // From config.tuning.parameters and config.tuning.bounds. Errors name the
  // tuning key and say why (unknown, not tunable, does not apply, bounds).
  static Status Build(const Config& config, ParameterSpace& space);
  // A space given directly (synthetic objectives in tests).
  static ParameterSpace FromParameters(std::vector<Parameter> parameters) {
    ParameterSpace space;
    space.parameters_ = std::move(parameters);
    return space;
  }

  const std::vector<Parameter>& parameters() const { return parameters_; }
  int size() const { return static_cast<int>(parameters_.size()); }

  std::vector<double> StartUnit() const;
  std::vector<double> StartPhysical() const;
  std::vector<double> ToPhysical(std::span<const double> unit) const;
  std::vector<double> ToUnit(std::span<const double> physical) const;

  // Sets every parameter in `config` (typed, validated like --set), then
  // validates the config as a whole.
  Status Apply(std::span<const double> physical, Config& config) const;

 private:
  std::vector<Parameter> parameters_;
};

// Every tunable field of the config, applying here or not (for
// `avoidlab tune --list` and the messages).
std::vector<ConfigKey> TunableKeys(const Config& config);

}  // namespace avoidlab
