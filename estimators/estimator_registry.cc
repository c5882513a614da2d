#include "avoidlab/estimators/estimator_registry.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include "avoidlab/estimators/builtin_estimators.h"

namespace avoidlab {
namespace {

struct Registry {
  std::vector<EstimatorRegistration> estimators;
  std::deque<std::string> name_storage;  // stable: names_ points into it
  std::vector<std::string_view> names;
  std::vector<RegisteredSection> sections;
};

Status AddToRegistry(Registry& r, EstimatorRegistration e);

Registry& TheRegistry() {
  static Registry* registry = [] {
    auto* r = new Registry;
    for (EstimatorRegistration& e : BuiltinEstimators()) {
      if (Status s = AddToRegistry(*r, std::move(e)); !s.ok()) {
        throw std::logic_error("built-in estimators: " + s.reason());
      }
    }
    return r;
  }();
  return *registry;
}

bool ValidName(std::string_view name) {
  if (name.empty() || name.front() < 'a' || name.front() > 'z') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// Every field of a section: a TOML key of lower-case letters, digits and
// '_', its default inside its allowed range, its search bounds (if it is
// tunable) inside that range with lo < hi (lo > 0 on a log scale). A
// section that breaks one would fail every later study, or dump TOML that
// does not read back.
class FieldDeclarationCheck final : public FieldVisitor {
 public:
  explicit FieldDeclarationCheck(std::string prefix)
      : prefix_(std::move(prefix)) {}
  Status status;

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    if (!Named(name)) return;
    const std::string saved = prefix_;
    prefix_ += std::string(name) + ".";
    fields(*this);
    prefix_ = saved;
  }
  void Real(const RealField& f, double&) override {
    if (Named(f.name)) Bounds(f.name, f.tunable, f.range);
  }
  void Integer(const IntegerField& f, long long&) override {
    if (Named(f.name)) {
      Bounds(f.name, f.tunable,
             Closed(static_cast<double>(f.lo), static_cast<double>(f.hi)));
    }
  }
  void Boolean(const BooleanField& f, bool&) override { Named(f.name); }
  void Choice(const ChoiceField& f, int&) override { Named(f.name); }
  void Text(const TextField& f, std::string&) override { Named(f.name); }
  void TextList(const TextListField& f, std::vector<std::string>&) override {
    Named(f.name);
  }
  void IntegerList(const IntegerListField& f,
                   std::vector<long long>&) override {
    Named(f.name);
  }
  void RealList(const RealListField& f, std::vector<double>&) override {
    Named(f.name);
  }
  void BoundsTable(const BoundsTableField& f, BoundsOverrides&) override {
    Named(f.name);
  }
  void SettingsTable(const SettingsTableField& f, Settings&) override {
    Named(f.name);
  }
  void TableList(const TableListField& f, TableListAccess&) override {
    Named(f.name);
  }

 private:
  bool Named(std::string_view name) {
    if (!status.ok()) return false;
    if (!ValidName(name)) {
      status = Status::Error(fmt::format(
          "{}'{}': a field name must be lower-case letters, digits and '_', "
          "starting with a letter (a TOML key)",
          prefix_, name));
      return false;
    }
    return true;
  }
  void Bounds(std::string_view name, const std::optional<Tunable>& t,
              const RealRange& range) {
    if (!t || !status.ok()) return;
    const std::string key = prefix_ + std::string(name);
    const std::string bounds =
        SearchBoundsText(t->lo, t->hi, t->scale, /*integer=*/false);
    if (!(std::isfinite(t->lo) && std::isfinite(t->hi) && t->lo < t->hi)) {
      status = Status::Error(
          fmt::format("{}: search bounds {} need finite lo < hi", key, bounds));
    } else if (t->scale == SearchScale::kLog && !(t->lo > 0.0)) {
      status = Status::Error(fmt::format(
          "{}: search bounds {} on a log scale need lo > 0", key, bounds));
    } else if (!range.Contains(t->lo) || !range.Contains(t->hi)) {
      status = Status::Error(
          fmt::format("{}: search bounds {} lie outside the allowed range {}",
                      key, bounds, range.ToString()));
    }
  }
  std::string prefix_;
};

Status CheckSection(const Registry& r, const EstimatorRegistration& e,
                    const OptionsSection& section) {
  const std::string key = "estimator." + section.name;
  if (!ValidName(section.name) || !section.defaults) {
    return Status::Error(fmt::format(
        "estimator {}: section {} needs a name of lower-case letters, digits "
        "and '_' and a default value",
        e.name, key));
  }
  {
    const std::unique_ptr<OptionsSectionValue> defaults =
        section.defaults->Clone();
    FieldDeclarationCheck check(key + ".");
    defaults->DescribeFields(check);
    if (!check.status.ok()) {
      return Status::Error(
          fmt::format("estimator {}: {}", e.name, check.status.reason()));
    }
    if (Status s = CheckFieldRanges(
            key, [&defaults](FieldVisitor& v) { defaults->DescribeFields(v); });
        !s.ok()) {
      return Status::Error(
          fmt::format("estimator {}: the default of {}", e.name, s.reason()));
    }
  }
  EstimatorBeliefs shared;
  std::vector<std::string> keys = DirectFieldNames(
      [&shared](FieldVisitor& v) { shared.DescribeFields(v, {}); });
  keys.insert(keys.end(), {"obstacles", "destination"});
  if (std::find(keys.begin(), keys.end(), section.name) != keys.end()) {
    return Status::Error(fmt::format(
        "estimator {}: section {} collides with the shared key {} of "
        "[estimator]",
        e.name, key, key));
  }
  for (const RegisteredSection& s : r.sections) {
    if (s.section.name == section.name &&
        !(s.section.defaults->Identity() == section.defaults->Identity())) {
      return Status::Error(fmt::format(
          "estimator {}: section {} collides with the section {} of "
          "estimator {} (a different options struct)",
          e.name, key, key, s.users.front()));
    }
    if (s.section.name != section.name &&
        s.section.defaults->Identity() == section.defaults->Identity()) {
      return Status::Error(fmt::format(
          "estimator {}: section {} has the options struct of section "
          "estimator.{} (estimator {}); one struct, one section",
          e.name, key, s.section.name, s.users.front()));
    }
  }
  return Status::Ok();
}

Status AddToRegistry(Registry& r, EstimatorRegistration e) {
  if (!ValidName(e.name)) {
    return Status::Error(fmt::format(
        "estimator name '{}': use lower-case letters, digits and '_', "
        "starting with a letter",
        e.name));
  }
  for (const EstimatorRegistration& first : r.estimators) {
    if (first.name == e.name) {
      return Status::Error(fmt::format(
          "estimator {} is registered twice: first \"{}\", then \"{}\"", e.name,
          first.description, e.description));
    }
  }
  if (!e.make) {
    return Status::Error(
        fmt::format("estimator {}: the registration has no factory", e.name));
  }
  for (const OptionsSection& section : e.sections) {
    if (Status s = CheckSection(r, e, section); !s.ok()) return s;
  }
  for (const OptionsSection& section : e.sections) {
    auto it = std::find_if(r.sections.begin(), r.sections.end(),
                           [&](const RegisteredSection& s) {
                             return s.section.name == section.name;
                           });
    if (it == r.sections.end()) {
      r.sections.push_back({section, {e.name}});
    } else {
      it->users.push_back(e.name);
    }
  }
  r.name_storage.push_back(e.name);
  r.names.push_back(r.name_storage.back());
  r.estimators.push_back(std::move(e));
  return Status::Ok();
}

}  // namespace

Status RegisterEstimator(EstimatorRegistration registration) {
  return AddToRegistry(TheRegistry(), std::move(registration));
}

std::span<const EstimatorRegistration> RegisteredEstimators() {
  return TheRegistry().estimators;
}

std::span<const std::string_view> RegisteredEstimatorNames() {
  return TheRegistry().names;
}

std::string RegisteredEstimatorList() {
  std::string list;
  for (std::string_view name : RegisteredEstimatorNames()) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

const EstimatorRegistration* FindEstimator(std::string_view name) {
  for (const EstimatorRegistration& e : TheRegistry().estimators) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

std::span<const RegisteredSection> RegisteredSections() {
  return TheRegistry().sections;
}

const OptionsSectionValue* RegisteredSectionDefaults(SectionIdentity identity) {
  for (const RegisteredSection& s : RegisteredSections()) {
    if (s.section.defaults->Identity() == identity) {
      return s.section.defaults.get();
    }
  }
  return nullptr;
}

std::unique_ptr<Estimator> MakeEstimator(std::string_view name,
                                         const EstimatorOptions& options) {
  const EstimatorRegistration* e = FindEstimator(name);
  if (!e) return nullptr;
  return e->make(options, options.sections.Only(e->sections));
}

}  // namespace avoidlab
