#include "avoidlab/common/fields.h"

#include <fmt/format.h>

#include <cmath>
#include <vector>

namespace avoidlab {

bool RealRange::Contains(double x) const {
  if (!std::isfinite(x)) return false;
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string RealRange::ToString() const {
  auto bound = [](double b) {
    if (std::isinf(b)) return std::string(b > 0 ? "inf" : "-inf");
    return FormatReal(b);
  };
  return fmt::format("{}{}, {}{}", lo_open ? '(' : '[', bound(lo), bound(hi),
                     hi_open ? ')' : ']');
}

std::string FormatReal(double value) {
  // {} in fmt gives the shortest round-trip representation.
  return fmt::format("{}", value);
}

std::string SearchBoundsText(double lo, double hi, SearchScale scale,
                             bool integer) {
  return fmt::format("{} [{}, {}]{}",
                     kSearchScaleNames[static_cast<int>(scale)], FormatReal(lo),
                     FormatReal(hi), integer ? " integer" : "");
}

std::string ListElementName(std::string_view name, std::size_t index) {
  return fmt::format("{}[{}]", name, index);
}

namespace {

class RangeCheckVisitor final : public FieldVisitor {
 public:
  explicit RangeCheckVisitor(std::string_view prefix) {
    if (!prefix.empty()) path_.emplace_back(prefix);
  }

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    path_.emplace_back(name);
    fields(*this);
    path_.pop_back();
  }
  void Real(const RealField& field, double& value) override {
    if (!first_error_.ok()) return;
    if (std::isnan(value)) {
      first_error_ =
          Status::Error(fmt::format("{}: value is NaN; allowed range {}",
                                    Key(field.name), field.range.ToString()));
    } else if (!field.range.Contains(value)) {
      first_error_ = Status::Error(fmt::format(
          "{}: value {} is out of range; allowed range {}", Key(field.name),
          FormatReal(value), field.range.ToString()));
    }
  }
  void Integer(const IntegerField& field, long long& value) override {
    if (!first_error_.ok()) return;
    if (value < field.lo || value > field.hi) {
      first_error_ = Status::Error(
          fmt::format("{}: value {} is out of range; allowed range [{}, {}]",
                      Key(field.name), value, field.lo, field.hi));
    }
  }
  void Boolean(const BooleanField&, bool&) override {}
  void Choice(const ChoiceField& field, int& index) override {
    if (!first_error_.ok()) return;
    if (index < 0 || index >= static_cast<int>(field.choices.size())) {
      first_error_ = Status::Error(
          fmt::format("{}: invalid choice index {}", Key(field.name), index));
    }
  }

  // Text and lists are checked by the component that reads them.
  void Text(const TextField&, std::string&) override {}
  void TextList(const TextListField&, std::vector<std::string>&) override {}
  void IntegerList(const IntegerListField& field,
                   std::vector<long long>& value) override {
    for (std::size_t i = 0; i < value.size() && first_error_.ok(); ++i) {
      if (value[i] < field.lo || value[i] > field.hi) {
        first_error_ = Status::Error(fmt::format(
            "{}: element {} = {} is out of range; allowed range [{}, {}]",
            Key(field.name), i, value[i], field.lo, field.hi));
      }
    }
  }
  void RealList(const RealListField& field,
                std::vector<double>& value) override {
    for (std::size_t i = 0; i < value.size() && first_error_.ok(); ++i) {
      if (!field.range.Contains(value[i])) {
        first_error_ = Status::Error(
            fmt::format("{}: element {} = {} is out of range; allowed range {}",
                        Key(field.name), i, value[i], field.range.ToString()));
      }
    }
  }
  void BoundsTable(const BoundsTableField& field,
                   BoundsOverrides& value) override {
    if (!first_error_.ok()) return;
    for (const auto& [key, bounds] : value) {
      for (const auto& bound : {bounds.lo, bounds.hi}) {
        if (bound && std::isnan(*bound)) {
          first_error_ = Status::Error(
              fmt::format("{}.{}: a bound is NaN", Key(field.name), key));
          return;
        }
      }
    }
  }

  // Settings are checked when they are applied (ApplySetting).
  void SettingsTable(const SettingsTableField&, Settings&) override {}
  void TableList(const TableListField& field, TableListAccess& list) override {
    for (std::size_t i = 0; i < list.Size() && first_error_.ok(); ++i) {
      path_.push_back(ListElementName(field.name, i));
      list.DescribeElement(i, *this);
      path_.pop_back();
    }
  }

  Status result() const { return first_error_; }

 private:
  std::string Key(std::string_view name) const {
    std::string key;
    for (const auto& p : path_) key += p + ".";
    return key + std::string(name);
  }
  std::vector<std::string> path_;
  Status first_error_;
};

}  // namespace

Status CheckOrdered(std::string_view section, std::string_view lo_key,
                    double lo, std::string_view hi_key, double hi) {
  if (lo <= hi) return Status::Ok();
  return Status::Error(fmt::format("{}.{} = {} must not exceed {}.{} = {}",
                                   section, lo_key, FormatReal(lo), section,
                                   hi_key, FormatReal(hi)));
}

Status CheckFieldRanges(
    std::string_view prefix,
    const std::function<void(FieldVisitor&)>& describe_fields) {
  RangeCheckVisitor visitor(prefix);
  describe_fields(visitor);
  return visitor.result();
}

namespace {

class NameVisitor final : public FieldVisitor {
 public:
  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>&,
               const AppliesWhen&) override {
    Add(name);
  }
  void Real(const RealField& f, double&) override { Add(f.name); }
  void Integer(const IntegerField& f, long long&) override { Add(f.name); }
  void Boolean(const BooleanField& f, bool&) override { Add(f.name); }
  void Choice(const ChoiceField& f, int&) override { Add(f.name); }
  void Text(const TextField& f, std::string&) override { Add(f.name); }
  void TextList(const TextListField& f, std::vector<std::string>&) override {
    Add(f.name);
  }
  void IntegerList(const IntegerListField& f,
                   std::vector<long long>&) override {
    Add(f.name);
  }
  void RealList(const RealListField& f, std::vector<double>&) override {
    Add(f.name);
  }
  void BoundsTable(const BoundsTableField& f, BoundsOverrides&) override {
    Add(f.name);
  }
  void SettingsTable(const SettingsTableField& f, Settings&) override {
    Add(f.name);
  }
  void TableList(const TableListField& f, TableListAccess&) override {
    Add(f.name);
  }
  std::vector<std::string> names;

 private:
  void Add(std::string_view name) { names.emplace_back(name); }
};

}  // namespace

std::vector<std::string> DirectFieldNames(
    const std::function<void(FieldVisitor&)>& describe_fields) {
  NameVisitor v;
  describe_fields(v);
  return std::move(v.names);
}

}  // namespace avoidlab
