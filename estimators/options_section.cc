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
  closed_ = other.closed_;
  values_.reserve(other.values_.size());
  for (const auto& v : other.values_) values_.push_back(v->Clone());
  return *this;
}

const OptionsSectionValue& EstimatorSections::Find(
    SectionIdentity identity) const {
  for (const auto& v : values_) {
    if (v->Identity() == identity) return *v;
  }
  if (closed_) {
    throw std::logic_error(std::string("an estimator read an options section "
                                       "its registration does not declare "
                                       "(type ") +
                           identity.type->name() + ")");
  }
  if (const OptionsSectionValue* d = RegisteredSectionDefaults(identity)) {
    return *d;
  }
  throw std::logic_error(std::string("no registered estimator declares an "
                                     "options section of type ") +
                         identity.type->name());
}

Status EstimatorSections::Validate() const {
  for (const auto& value : values_) {
    if (Status s = value->Validate(); !s.ok()) return s;
  }
  return Status::Ok();
}

EstimatorSections EstimatorSections::Only(
    const std::vector<OptionsSection>& declared) const {
  EstimatorSections only;
  only.closed_ = true;
  for (const OptionsSection& section : declared) {
    bool found = false;
    for (const auto& v : values_) {
      if (v->Identity() == section.defaults->Identity()) {
        only.values_.push_back(v->Clone());
        found = true;
      }
    }
    if (!found) {
      const OptionsSectionValue* d =
          RegisteredSectionDefaults(section.defaults->Identity());
      only.values_.push_back((d ? *d : *section.defaults).Clone());
    }
  }
  return only;
}

OptionsSectionValue& EstimatorSections::Materialize(SectionIdentity identity) {
  for (const auto& v : values_) {
    if (v->Identity() == identity) return *v;
  }
  if (closed_) Find(identity);  // throws
  values_.push_back(Find(identity).Clone());
  return *values_.back();
}

}  // namespace avoidlab
