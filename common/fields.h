#pragma once

// Options structs describe their fields once, through a FieldVisitor: name,
// allowed range, unit and documentation, and for tunable fields their search
// bounds, scale and when they apply. The same description drives range
// validation, the TOML loader, `avoidlab config --dump`, the key reference in
// docs/config.md and the parameter space of the tuning layer.

#include <array>
#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"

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
inline RealRange OpenClosed(double lo, double hi) {
  return {lo, hi, true, false};
}
inline RealRange Open(double lo, double hi) { return {lo, hi, true, true}; }
// Every finite real.
inline RealRange AnyFinite() {
  return {-std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity(), true, true};
}

// How the tuning layer searches a field (the field's own declaration, so the
// tuner needs no knowledge of the component): finite default bounds inside
// the field's allowed range, a linear or log scale, and whether the field is
// part of the default search space of its component.
enum class SearchScale { kLinear = 0, kLog = 1 };
inline constexpr std::array<std::string_view, 2> kSearchScaleNames = {"linear",
                                                                      "log"};

struct Tunable {
  double lo = 0.0;
  double hi = 0.0;
  SearchScale scale = SearchScale::kLinear;
  bool in_default_space = true;
};
inline Tunable SearchLinear(double lo, double hi) {
  return {lo, hi, SearchScale::kLinear, true};
}
inline Tunable SearchLog(double lo, double hi) {
  return {lo, hi, SearchScale::kLog, true};
}
// Tunable on request (listed in tuning.parameters), not by default.
inline Tunable OnRequest(Tunable t) {
  t.in_default_space = false;
  return t;
}

// When a section or a field applies, e.g. "a track uses spherical_ekf". The
// predicate reads the options struct that declares it (capture `this`); an
// empty predicate always holds.
struct AppliesWhen {
  std::string_view description;
  std::function<bool()> holds;
  bool Holds() const { return !holds || holds(); }
};

struct RealField {
  std::string_view name;
  RealRange range;
  std::string_view unit;  // "m", "s", "rad^2/s", "" for dimensionless
  std::string_view doc;
  std::optional<Tunable> tunable{};  // searchable by the tuning layer
  AppliesWhen when{};                // when the tunable applies
};

struct IntegerField {
  std::string_view name;
  long long lo;
  long long hi;
  std::string_view doc;
  std::optional<Tunable> tunable{};  // searched over whole numbers
  AppliesWhen when{};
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

// Free text, checked by the component that reads it (an algorithm name, an
// objective expression).
struct TextField {
  std::string_view name;
  std::string_view doc;
};

// A list of strings (key paths, `key=value` settings).
struct TextListField {
  std::string_view name;
  std::string_view doc;
};

// A list of integers, each in [lo, hi] (the run counts of racing stages);
// the component that reads it checks how they relate to each other.
struct IntegerListField {
  std::string_view name;
  long long lo;
  long long hi;
  std::string_view doc;
};

// A list of reals, each in `range` (the weights of tuning scenarios).
struct RealListField {
  std::string_view name;
  RealRange range;
  std::string_view doc;
};

// Per-key overrides of the declared search bounds: a table keyed by the
// parameter's key path, e.g. [tuning.bounds] estimator.a1 = { lo = 0.1 }.
struct BoundsOverride {
  std::optional<double> lo;
  std::optional<double> hi;
  std::optional<SearchScale> scale;
  bool operator==(const BoundsOverride&) const = default;
};
using BoundsOverrides = std::map<std::string, BoundsOverride>;
struct BoundsTableField {
  std::string_view name;
  std::string_view doc;
};

// One `"key.path" = value` entry of a settings table: the meaning of
// `--set key.path=value`, kept as TOML scalar text ("\"ngg\"", "0.5",
// "true") that ApplySetting accepts.
struct Setting {
  std::string key;
  std::string value;
  bool operator==(const Setting&) const = default;
};
using Settings = std::vector<Setting>;  // in the order written
// A table of settings, inline or not: set = { "guidance.law" = "ngg" }.
// Only scalar values; arrays and tables belong in an overlay file.
struct SettingsTableField {
  std::string_view name;
  std::string_view doc;
};

class FieldVisitor;

// A TOML array of tables ([[name]]): a list whose elements are options
// structs with their own DescribeFields. The keys of element i are
// "name[i].key" in messages (0-based, in the order written). Visitors reach
// the elements through this interface; TableListMember adapts a vector.
class TableListAccess {
 public:
  virtual std::size_t Size() const = 0;
  // Shrinks, or grows with default elements.
  virtual void Resize(std::size_t size) = 0;
  virtual void DescribeElement(std::size_t index, FieldVisitor& v) = 0;
  // The fields of a default element (the key listing names them once).
  virtual void DescribeDefault(FieldVisitor& v) = 0;

 protected:
  ~TableListAccess() = default;
};
struct TableListField {
  std::string_view name;
  std::string_view doc;
};

class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;
  // A sub-section; `when` says when its fields apply (tunables only).
  virtual void Section(std::string_view name, std::string_view doc,
                       const std::function<void(FieldVisitor&)>& fields,
                       const AppliesWhen& when) = 0;
  void Section(std::string_view name, std::string_view doc,
               const std::function<void(FieldVisitor&)>& fields) {
    Section(name, doc, fields, AppliesWhen{});
  }
  virtual void Real(const RealField& field, double& value) = 0;
  virtual void Integer(const IntegerField& field, long long& value) = 0;
  virtual void Boolean(const BooleanField& field, bool& value) = 0;
  // `index` indexes field.choices.
  virtual void Choice(const ChoiceField& field, int& index) = 0;
  virtual void Text(const TextField& field, std::string& value) = 0;
  virtual void TextList(const TextListField& field,
                        std::vector<std::string>& value) = 0;
  virtual void IntegerList(const IntegerListField& field,
                           std::vector<long long>& value) = 0;
  virtual void RealList(const RealListField& field,
                        std::vector<double>& value) = 0;
  virtual void BoundsTable(const BoundsTableField& field,
                           BoundsOverrides& value) = 0;
  virtual void SettingsTable(const SettingsTableField& field,
                             Settings& value) = 0;
  virtual void TableList(const TableListField& field,
                         TableListAccess& list) = 0;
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

// A std::vector<T> member as a list of tables; T has DescribeFields.
template <class T>
void TableListMember(FieldVisitor& v, const TableListField& field,
                     std::vector<T>& items) {
  class VectorAccess final : public TableListAccess {
   public:
    explicit VectorAccess(std::vector<T>& items) : items_(items) {}
    std::size_t Size() const override { return items_.size(); }
    void Resize(std::size_t size) override { items_.resize(size); }
    void DescribeElement(std::size_t index, FieldVisitor& visitor) override {
      items_.at(index).DescribeFields(visitor);
    }
    void DescribeDefault(FieldVisitor& visitor) override {
      T element{};
      element.DescribeFields(visitor);
    }

   private:
    std::vector<T>& items_;
  };
  VectorAccess access(items);
  v.TableList(field, access);
}

// "variant[2]": the path part of element `index` of list of tables `name`.
std::string ListElementName(std::string_view name, std::size_t index);

// Checks every described field against its range; the message names the key
// path (prefix + field, "compare.variant[2].name" in a list of tables) and
// the allowed range.
Status CheckFieldRanges(
    std::string_view prefix,
    const std::function<void(FieldVisitor&)>& describe_fields);

// The names of the fields and sections `describe_fields` visits directly
// (not those inside its sections), in order.
std::vector<std::string> DirectFieldNames(
    const std::function<void(FieldVisitor&)>& describe_fields);

// "<section>.<lo_key> = lo must not exceed <section>.<hi_key> = hi" unless
// lo <= hi: the two ends of a declared range.
Status CheckOrdered(std::string_view section, std::string_view lo_key,
                    double lo, std::string_view hi_key, double hi);

template <class Options>
Status CheckOptionFields(const Options& options, std::string_view prefix) {
  Options copy = options;
  return CheckFieldRanges(prefix,
                          [&copy](FieldVisitor& v) { copy.DescribeFields(v); });
}

// Shortest text that reads back as the same double ("0.1", "1e-06", "20").
std::string FormatReal(double value);

// "log [1e-08, 0.1]", "linear [1, 10] integer".
std::string SearchBoundsText(double lo, double hi, SearchScale scale,
                             bool integer);

}  // namespace avoidlab
