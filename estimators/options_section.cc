#include "avoidlab/estimators/options_section.h"

#include <stdexcept>
#include <string>

namespace avoidlab {

EstimatorSections::EstimatorSections(const EstimatorSections& other) {
  *this = other;
}

EstimatorSections& EstimatorSections::operator=(
    const EstimatorSections& other) {
  if (this == &other) return *this;
  values_.clear();
  values_.reserve(other.values_.size());
  for (const auto& v : other.values_) values_.push_back(v->Clone());
  return *this;
}

const OptionsSectionValue& EstimatorSections::Find(
    const std::type_info& type) const {
  for (const auto& v : values_) {
    if (v->Type() == type) return *v;
  }
  if (const OptionsSectionValue* d = RegisteredSectionDefaults(type)) return *d;
  throw std::logic_error(std::string("no registered estimator declares an "
                                     "options section of type ") +
                         type.name());
}

OptionsSectionValue& EstimatorSections::Materialize(
    const std::type_info& type) {
  for (const auto& v : values_) {
    if (v->Type() == type) return *v;
  }
  values_.push_back(Find(type).Clone());
  return *values_.back();
}

}  // namespace avoidlab
