#include "avoidlab/tuning/parameter_space.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "avoidlab/config/config_access.h"

namespace avoidlab {

double Parameter::ToUnit(double physical) const {
  double u;
  if (scale == SearchScale::kLog) {
    u = (std::log(physical) - std::log(lo)) / (std::log(hi) - std::log(lo));
  } else {
    u = (physical - lo) / (hi - lo);
  }
  return std::clamp(u, 0.0, 1.0);
}

double Parameter::ToPhysical(double unit) const {
  const double u = std::clamp(unit, 0.0, 1.0);
  // The start maps back to the config's value exactly (exp(log(x)) need not).
  if (u == ToUnit(start)) return start;
  double x;
  if (u == 0.0) {
    x = lo;
  } else if (u == 1.0) {
    x = hi;
  } else if (scale == SearchScale::kLog) {
    x = std::exp(std::log(lo) + u * (std::log(hi) - std::log(lo)));
  } else {
    x = lo + u * (hi - lo);
  }
  if (integer) x = std::round(x);
  return std::clamp(x, lo, hi);
}

std::string Parameter::BoundsText() const {
  return SearchBoundsText(lo, hi, scale, integer);
}

std::vector<ConfigKey> TunableKeys(const Config& config) {
  std::vector<ConfigKey> keys = ListConfigKeys(config);
  std::erase_if(keys, [](const ConfigKey& k) { return !k.tunable; });
  return keys;
}

namespace {

Status CheckBounds(const Parameter& p, const RealRange& valid,
                   const std::string& where) {
  const std::string text = p.BoundsText();
  if (!std::isfinite(p.lo) || !std::isfinite(p.hi)) {
    return Status::Error(fmt::format(
        "{}: search bounds {} must be finite (the search runs in the unit "
        "box; global algorithms need finite bounds)",
        where, text));
  }
  if (!(p.lo < p.hi)) {
    return Status::Error(
        fmt::format("{}: search bounds {} are inverted or empty; need lo < hi",
                    where, text));
  }
  if (p.scale == SearchScale::kLog && p.lo <= 0.0) {
    return Status::Error(
        fmt::format("{}: log scale needs lo > 0, got {}", where, text));
  }
  if (!valid.Contains(p.lo) || !valid.Contains(p.hi)) {
    return Status::Error(
        fmt::format("{}: search bounds {} leave the allowed range {} of {}",
                    where, text, valid.ToString(), p.key));
  }
  if (p.integer && (p.lo != std::floor(p.lo) || p.hi != std::floor(p.hi))) {
    return Status::Error(fmt::format(
        "{}: {} is an integer; its bounds must be whole numbers, got {}", where,
        p.key, text));
  }
  return Status::Ok();
}

}  // namespace

Status ParameterSpace::Build(const Config& config, ParameterSpace& space) {
  const std::vector<ConfigKey> keys = ListConfigKeys(config);
  std::map<std::string, const ConfigKey*> by_key;
  for (const ConfigKey& k : keys) by_key[k.key] = &k;

  // The requested keys, in order, without repeats.
  std::vector<const ConfigKey*> chosen;
  auto add = [&chosen](const ConfigKey* k) {
    if (std::find(chosen.begin(), chosen.end(), k) == chosen.end()) {
      chosen.push_back(k);
    }
  };
  if (config.tuning.parameters.empty()) {
    return Status::Error(
        "tuning.parameters: empty; give key paths or [\"default\"]");
  }
  for (const std::string& name : config.tuning.parameters) {
    if (name == "default") {
      int n = 0;
      for (const ConfigKey& k : keys) {
        if (k.tunable && k.tunable->in_default_space && k.applies) {
          add(&k);
          ++n;
        }
      }
      if (n == 0) {
        return Status::Error(
            "tuning.parameters: \"default\" selects nothing: no tunable in the "
            "default space applies to this config");
      }
      continue;
    }
    const auto it = by_key.find(name);
    if (it == by_key.end()) {
      return Status::Error(fmt::format(
          "tuning.parameters: unknown key '{}' (`avoidlab tune --list` shows "
          "the tunable keys)",
          name));
    }
    const ConfigKey& k = *it->second;
    if (!k.tunable) {
      return Status::Error(fmt::format(
          "tuning.parameters: '{}' is not tunable (`avoidlab tune --list` "
          "shows the tunable keys)",
          name));
    }
    if (!k.applies) {
      return Status::Error(fmt::format(
          "tuning.parameters: '{}' does not apply to this config: it applies "
          "only when {}",
          name, k.condition));
    }
    add(&k);
  }

  for (const auto& [key, bounds] : config.tuning.bounds) {
    const bool searched =
        std::any_of(chosen.begin(), chosen.end(),
                    [&key](const ConfigKey* k) { return k->key == key; });
    if (!searched) {
      return Status::Error(fmt::format(
          "tuning.bounds.{}: '{}' is not one of the searched parameters "
          "(tuning.parameters)",
          key, key));
    }
  }

  std::vector<Parameter> parameters;
  for (const ConfigKey* k : chosen) {
    Parameter p;
    p.key = k->key;
    p.integer = k->type == "integer";
    p.lo = k->tunable->lo;
    p.hi = k->tunable->hi;
    p.scale = k->tunable->scale;
    p.unit = k->unit;
    p.doc = k->doc;
    std::string where = p.key + " (declared search bounds)";
    if (const auto o = config.tuning.bounds.find(p.key);
        o != config.tuning.bounds.end()) {
      if (o->second.lo) p.lo = *o->second.lo;
      if (o->second.hi) p.hi = *o->second.hi;
      if (o->second.scale) p.scale = *o->second.scale;
      where = "tuning.bounds." + p.key;
    }
    if (Status s = CheckBounds(p, k->range, where); !s.ok()) return s;
    if (Status s = GetNumber(config, p.key, p.start); !s.ok()) return s;
    if (p.start < p.lo || p.start > p.hi) {
      return Status::Error(fmt::format(
          "{}: the config's value {} (the search's start) is outside the "
          "search bounds {}; change the value or set tuning.bounds.{}",
          p.key, FormatReal(p.start), p.BoundsText(), p.key));
    }
    parameters.push_back(std::move(p));
  }
  space.parameters_ = std::move(parameters);
  return Status::Ok();
}

std::vector<double> ParameterSpace::StartUnit() const {
  return ToUnit(StartPhysical());
}

std::vector<double> ParameterSpace::StartPhysical() const {
  std::vector<double> x;
  for (const Parameter& p : parameters_) x.push_back(p.start);
  return x;
}

std::vector<double> ParameterSpace::ToPhysical(
    std::span<const double> unit) const {
  std::vector<double> x(parameters_.size());
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    x[i] = parameters_[i].ToPhysical(unit[i]);
  }
  return x;
}

std::vector<double> ParameterSpace::ToUnit(
    std::span<const double> physical) const {
  std::vector<double> u(parameters_.size());
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    u[i] = parameters_[i].ToUnit(physical[i]);
  }
  return u;
}

Status ParameterSpace::Apply(std::span<const double> physical,
                             Config& config) const {
  Config candidate = config;
  for (std::size_t i = 0; i < parameters_.size(); ++i) {
    if (Status s = SetNumber(candidate, parameters_[i].key, physical[i]);
        !s.ok()) {
      return s;
    }
  }
  if (Status s = candidate.Validate(); !s.ok()) return s;
  config = std::move(candidate);
  return Status::Ok();
}

}  // namespace avoidlab
