#include "avoidlab/config/config_access.h"

#include <fmt/format.h>

#include <cmath>
#include <string>
#include <vector>

namespace avoidlab {
namespace {

// Finds one key while walking the fields; reads or writes it on the way.
class KeyAccessVisitor final : public FieldVisitor {
 public:
  KeyAccessVisitor(std::string_view key, const double* new_value)
      : key_(key), new_value_(new_value) {}

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    path_.emplace_back(name);
    // Only descend into sections on the way to the key.
    const std::string prefix = Prefix();
    if (key_.compare(0, prefix.size(), prefix) == 0) fields(*this);
    path_.pop_back();
  }
  void Real(const RealField& f, double& value) override {
    if (!Matches(f.name)) return;
    found_ = true;
    if (!new_value_) {
      value_ = value;
      return;
    }
    const double x = *new_value_;
    if (std::isnan(x)) {
      error_ = fmt::format("{}: value is NaN; allowed range {}", key_,
                           f.range.ToString());
    } else if (!f.range.Contains(x)) {
      error_ = fmt::format("{}: value {} is out of range; allowed range {}",
                           key_, FormatReal(x), f.range.ToString());
    } else {
      value = x;
    }
  }
  void Integer(const IntegerField& f, long long& value) override {
    if (!Matches(f.name)) return;
    found_ = true;
    if (!new_value_) {
      value_ = static_cast<double>(value);
      return;
    }
    const double x = *new_value_;
    if (!(x == std::floor(x))) {
      error_ = fmt::format(
          "{}: expected an integer, got {}; allowed range "
          "[{}, {}]",
          key_, FormatReal(x), f.lo, f.hi);
    } else if (x < static_cast<double>(f.lo) || x > static_cast<double>(f.hi) ||
               std::abs(x) >= 0x1p63) {  // the cast below must be defined
      error_ = fmt::format(
          "{}: value {} is out of range; allowed range [{}, "
          "{}]",
          key_, FormatReal(x), f.lo, f.hi);
    } else {
      value = static_cast<long long>(x);
    }
  }
  void Boolean(const BooleanField& f, bool&) override {
    NotANumber(f.name, "a boolean");
  }
  void Choice(const ChoiceField& f, int&) override {
    NotANumber(f.name, "a choice");
  }
  void Text(const TextField& f, std::string&) override {
    NotANumber(f.name, "text");
  }
  void TextList(const TextListField& f, std::vector<std::string>&) override {
    NotANumber(f.name, "a list");
  }
  void IntegerList(const IntegerListField& f,
                   std::vector<long long>&) override {
    NotANumber(f.name, "a list");
  }
  void RealList(const RealListField& f, std::vector<double>&) override {
    NotANumber(f.name, "a list");
  }
  void BoundsTable(const BoundsTableField& f, BoundsOverrides&) override {
    NotANumber(f.name, "a table");
  }
  void SettingsTable(const SettingsTableField& f, Settings&) override {
    NotANumber(f.name, "a table");
  }
  // "compare.variant[2].x": the field of element 2.
  void TableList(const TableListField& f, TableListAccess& list) override {
    NotANumber(f.name, "a list of tables");
    for (std::size_t i = 0; i < list.Size(); ++i) {
      path_.push_back(ListElementName(f.name, i));
      const std::string prefix = Prefix();
      if (key_.compare(0, prefix.size(), prefix) == 0) {
        list.DescribeElement(i, *this);
      }
      path_.pop_back();
    }
  }

  Status Result() const {
    if (!found_) return Status::Error(fmt::format("unknown key '{}'", key_));
    if (!error_.empty()) return Status::Error(error_);
    return Status::Ok();
  }
  double value() const { return value_; }

 private:
  std::string Prefix() const {
    std::string p;
    for (const auto& part : path_) p += part + ".";
    return p;
  }
  bool Matches(std::string_view name) const {
    return key_ == Prefix() + std::string(name);
  }
  void NotANumber(std::string_view name, std::string_view what) {
    if (!Matches(name)) return;
    found_ = true;
    error_ = fmt::format("{}: is {}, not a number", key_, what);
  }

  std::string key_;
  const double* new_value_;  // null: read
  std::vector<std::string> path_;
  bool found_ = false;
  double value_ = 0.0;
  std::string error_;
};

}  // namespace

Status GetNumber(const Config& config, std::string_view key, double& value) {
  Config copy = config;
  KeyAccessVisitor visitor(key, nullptr);
  copy.DescribeFields(visitor);
  if (Status s = visitor.Result(); !s.ok()) return s;
  value = visitor.value();
  return Status::Ok();
}

Status SetNumber(Config& config, std::string_view key, double value) {
  Config candidate = config;
  KeyAccessVisitor visitor(key, &value);
  candidate.DescribeFields(visitor);
  if (Status s = visitor.Result(); !s.ok()) return s;
  config = std::move(candidate);
  return Status::Ok();
}

}  // namespace avoidlab
