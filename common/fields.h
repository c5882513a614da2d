#pragma once

// Options structs describe their fields once, through a FieldVisitor: name,
// allowed range, unit and documentation. The same description drives range
// validation, the TOML loader, `avoidlab config --dump`, the key reference in
// the README and the tunable-parameter list of the tuning layer.

#include <array>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>

#include "common/status.h"

namespace avoidlab {

struct RealRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;

  bool Contains(double x) const;
  std::string ToString() const;  // "[0, 1]", "(0, inf)"
};

inline RealRange Closed(double lo, double hi) { return {lo, hi, false, false}; }
inline RealRange Positive() {
  return {0.0, std::numeric_limits<double>::infinity(), true, true};
}
inline RealRange NonNegative() {
  return {0.0, std::numeric_limits<double>::infinity(), false, true};
}
inline RealRange OpenClosed(double lo, double hi) { return {lo, hi, true, false}; }
inline RealRange Open(double lo, double hi) { return {lo, hi, true, true}; }

struct RealField {
  std::string_view name;
  RealRange range;
  std::string_view unit;  // "m", "s", "rad^2/s", "" for dimensionless
  std::string_view doc;
  bool tunable = false;  // searchable by the tuning layer
};

struct IntegerField {
  std::string_view name;
  long long lo;
  long long hi;
  std::string_view doc;
};

struct BooleanField {
  std::string_view name;
  std::string_view doc;
};

struct ChoiceField {
  std::string_view name;
  std::span<const std::string_view> choices;
  std::string_view doc;
};

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  virtual void Section(std::string_view name, std::string_view doc,
                       const std::function<void(FieldVisitor&)>& fields) = 0;
  virtual void Real(const RealField& field, double& value) = 0;
  virtual void Integer(const IntegerField& field, long long& value) = 0;
  virtual void Boolean(const BooleanField& field, bool& value) = 0;
  // `index` indexes field.choices.
  virtual void Choice(const ChoiceField& field, int& index) = 0;
};

// Adapters so options structs can keep natural member types.
inline void IntegerMember(FieldVisitor& v, const IntegerField& field,
                          int& value) {
  long long wide = value;
  v.Integer(field, wide);
  value = static_cast<int>(wide);
}

template <class Enum, std::size_t N>
void EnumMember(FieldVisitor& v, std::string_view name,
                const std::array<std::string_view, N>& names,
                std::string_view doc, Enum& value) {
  int index = static_cast<int>(value);
  v.Choice(ChoiceField{name, std::span<const std::string_view>(names), doc},
           index);
  value = static_cast<Enum>(index);
}

// Checks every described field against its range; the message names the key
// path (prefix + field) and the allowed range.
Status CheckFieldRanges(
    std::string_view prefix,
    const std::function<void(FieldVisitor&)>& describe_fields);

template <class Options>
Status CheckOptionFields(const Options& options, std::string_view prefix) {
  Options copy = options;
  return CheckFieldRanges(prefix,
                          [&copy](FieldVisitor& v) { copy.DescribeFields(v); });
}

// Shortest text that reads back as the same double ("0.1", "1e-06", "20").
std::string FormatReal(double value);

}  // namespace avoidlab
