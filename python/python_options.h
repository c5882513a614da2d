#pragma once

// The options section of an estimator written in Python: its fields are
// declared at registration (avoidlab.Real, Integer, Boolean, Text), so the
// struct is one type for every Python estimator and the declaration tells
// the sections apart (SectionIdentity::declaration).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "avoidlab/estimators/options_section.h"

namespace avoidlab::python {

struct PythonField {
  enum class Kind { kReal, kInteger, kBoolean, kText };
  Kind kind = Kind::kReal;
  std::string name;
  std::string unit;
  std::string doc;
  RealRange range;           // real
  long long lo = 0, hi = 0;  // integer
  std::optional<Tunable> tunable;
  double real = 0.0;
  long long integer = 0;
  bool boolean = false;
  std::string text;
};

// The declaration: the section's fields with their defaults.
struct PythonSectionDeclaration {
  std::vector<PythonField> fields;
};

class PythonOptions final : public OptionsSectionValue {
 public:
  explicit PythonOptions(std::shared_ptr<const PythonSectionDeclaration> d)
      : declaration_(std::move(d)), fields_(declaration_->fields) {}
  std::unique_ptr<OptionsSectionValue> Clone() const override {
    return std::make_unique<PythonOptions>(*this);
  }
  void DescribeFields(FieldVisitor& v) override {
    for (PythonField& f : fields_) {
      switch (f.kind) {
        case PythonField::Kind::kReal:
          v.Real({f.name, f.range, f.unit, f.doc, f.tunable}, f.real);
          break;
        case PythonField::Kind::kInteger:
          v.Integer({f.name, f.lo, f.hi, f.doc, f.tunable}, f.integer);
          break;
        case PythonField::Kind::kBoolean:
          v.Boolean({f.name, f.doc}, f.boolean);
          break;
        case PythonField::Kind::kText:
          v.Text({f.name, f.doc}, f.text);
          break;
      }
    }
  }
  SectionIdentity Identity() const override {
    return {&typeid(PythonOptions), declaration_.get()};
  }
  const std::vector<PythonField>& fields() const { return fields_; }

 private:
  std::shared_ptr<const PythonSectionDeclaration> declaration_;
  std::vector<PythonField> fields_;
};

}  // namespace avoidlab::python
