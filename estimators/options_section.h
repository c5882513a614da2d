#pragma once

// An estimator's own options section, [estimator.<name>]: any struct with a
// DescribeFields (common/fields.h), declared in the estimator's
// registration (estimator_registry.h) and held here by type. Several
// estimators may read one section (the three UKFs read [estimator.ukf]); a
// section is identified by its name and its struct type.

#include <memory>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// What identifies a section's value: its struct type, and for structs
// whose fields are declared at run time (a Python estimator's options) the
// declaration it was made from.
struct SectionIdentity {
  const std::type_info* type = nullptr;
  const void* declaration = nullptr;
  bool operator==(const SectionIdentity& o) const {
    return *type == *o.type && declaration == o.declaration;
  }
};

// One section's value behind a type-erased interface.
class OptionsSectionValue {
 public:
  virtual ~OptionsSectionValue() = default;
  virtual std::unique_ptr<OptionsSectionValue> Clone() const = 0;
  virtual void DescribeFields(FieldVisitor& v) = 0;
  virtual SectionIdentity Identity() const = 0;
  // The checks across its fields (the struct's own Validate, if it has
  // one); each field's range is checked with the rest of [estimator].
  virtual Status Validate() const { return Status::Ok(); }
};

template <class Options>
class OptionsSectionOf final : public OptionsSectionValue {
 public:
  explicit OptionsSectionOf(Options value) : value(std::move(value)) {}
  std::unique_ptr<OptionsSectionValue> Clone() const override {
    return std::make_unique<OptionsSectionOf>(value);
  }
  void DescribeFields(FieldVisitor& v) override { value.DescribeFields(v); }
  SectionIdentity Identity() const override { return {&typeid(Options)}; }
  Status Validate() const override {
    if constexpr (requires { value.Validate(); }) {
      return value.Validate();
    } else {
      return Status::Ok();
    }
  }
  Options value;
};

// A section as a registration declares it: its name below [estimator], a
// one-line doc and the default value.
struct OptionsSection {
  std::string name;
  std::string doc;
  std::shared_ptr<const OptionsSectionValue> defaults;
};
template <class Options>
OptionsSection MakeOptionsSection(std::string name, std::string doc,
                                  Options defaults = {}) {
  return {std::move(name), std::move(doc),
          std::make_shared<OptionsSectionOf<Options>>(std::move(defaults))};
}

// The section an options struct names itself: Options::kSection and
// Options::kSectionDoc (for a struct that several estimators read).
template <class Options>
OptionsSection MakeOptionsSection(Options defaults = {}) {
  return MakeOptionsSection<Options>(std::string(Options::kSection),
                                     std::string(Options::kSectionDoc),
                                     std::move(defaults));
}

// The registered default of the section `identity` (null when no
// registered estimator declares one); estimator_registry.cc.
const OptionsSectionValue* RegisteredSectionDefaults(SectionIdentity identity);

// The values of the sections of one config, by struct type. A section that
// was never set reads as its registered default, so a config made before a
// plug-in registered still has the plug-in's section.
class EstimatorSections {
 public:
  EstimatorSections() = default;
  EstimatorSections(const EstimatorSections& other);
  EstimatorSections& operator=(const EstimatorSections& other);
  EstimatorSections(EstimatorSections&&) noexcept = default;
  EstimatorSections& operator=(EstimatorSections&&) noexcept = default;

  // The section of struct type Options; throws std::logic_error when no
  // registered estimator declares one (a registration that forgot it).
  template <class Options>
  const Options& Get() const {
    return Cast<Options>(Find({&typeid(Options)}));
  }
  template <class Options>
  Options& Get() {
    return Cast<Options>(Materialize({&typeid(Options)}));
  }

  // The value of the section `identity`, created from its default when
  // missing (the config readers and writers visit it through this).
  OptionsSectionValue& Materialize(SectionIdentity identity);
  // The value of the section `identity` (its default when never set).
  const OptionsSectionValue& Find(SectionIdentity identity) const;

  // Every section set's Validate (the defaults are valid), the first
  // failure.
  Status Validate() const;

  // Only the sections `declared` (what a factory is given): Get of any
  // other struct throws std::logic_error naming it.
  EstimatorSections Only(const std::vector<OptionsSection>& declared) const;

 private:
  template <class Options>
  static Options& Cast(const OptionsSectionValue& value) {
    return const_cast<OptionsSectionOf<Options>&>(
               static_cast<const OptionsSectionOf<Options>&>(value))
        .value;
  }

  std::vector<std::unique_ptr<OptionsSectionValue>> values_;
  bool closed_ = false;  // Only: no registered defaults beyond values_
};

}  // namespace avoidlab
