// _avoidlab.Config: a resolved configuration with the command line's
// validation (--set, --config, --overlay), its values read by key path
// without a text round trip, and the key listing.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/python/bindings.h"
#include "avoidlab/python/python_values.h"
#include "avoidlab/tuning/tuning_plan.h"

namespace py = pybind11;

namespace avoidlab::python {
namespace {

// The value of one key, walking the declared fields: a leaf as a Python
// value; a section, or a table-valued key, is taken from the config's JSON.
class ValueFinder final : public FieldVisitor {
 public:
  explicit ValueFinder(std::string key) : key_(std::move(key)) {}
  std::optional<py::object> found;
  bool from_json = false;

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    const std::string here = Path(name);
    if (here == key_) {
      from_json = true;
    } else if (key_.starts_with(here + ".")) {
      path_.emplace_back(name);
      fields(*this);
      path_.pop_back();
    }
  }
  void Real(const RealField& f, double& v) override {
    if (Here(f.name)) found = py::float_(v);
  }
  void Integer(const IntegerField& f, long long& v) override {
    if (Here(f.name)) found = py::int_(v);
  }
  void Boolean(const BooleanField& f, bool& v) override {
    if (Here(f.name)) found = py::bool_(v);
  }
  void Choice(const ChoiceField& f, int& index) override {
    if (Here(f.name)) {
      found = py::str(std::string(f.choices[static_cast<std::size_t>(index)]));
    }
  }
  void Text(const TextField& f, std::string& v) override {
    if (Here(f.name)) found = py::str(v);
  }
  void TextList(const TextListField& f, std::vector<std::string>& v) override {
    if (Here(f.name)) found = py::cast(v);
  }
  void IntegerList(const IntegerListField& f,
                   std::vector<long long>& v) override {
    if (Here(f.name)) found = py::cast(v);
  }
  void RealList(const RealListField& f, std::vector<double>& v) override {
    if (Here(f.name)) found = py::cast(v);
  }
  void BoundsTable(const BoundsTableField& f, BoundsOverrides&) override {
    from_json = from_json || Here(f.name);
  }
  void SettingsTable(const SettingsTableField& f, Settings&) override {
    from_json = from_json || Here(f.name);
  }
  void TableList(const TableListField& f, TableListAccess&) override {
    from_json = from_json || Here(f.name);
  }

 private:
  std::string Path(std::string_view name) const {
    std::string p;
    for (const std::string& part : path_) p += part + ".";
    return p + std::string(name);
  }
  bool Here(std::string_view name) const { return Path(name) == key_; }
  std::string key_;
  std::vector<std::string> path_;
};

py::object GetValue(const Config& config, const std::string& key) {
  Config copy = config;  // DescribeFields visits mutable members
  ValueFinder finder(key);
  copy.DescribeFields(finder);
  if (finder.found) return *finder.found;
  if (finder.from_json) {
    nlohmann::json node = ConfigToJson(config);
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = key.find('.', start);
      node = nlohmann::json(node.at(key.substr(start, dot - start)));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    return JsonToPython(node);
  }
  throw py::key_error(key +
                      ": no such key (avoidlab.Config().keys() lists them)");
}

py::dict KeyDict(const ConfigKey& k) {
  py::dict d;
  d["key"] = k.key;
  d["type"] = k.type;
  d["value"] = k.default_value;
  d["allowed"] = k.allowed;
  d["unit"] = k.unit;
  d["doc"] = k.doc;
  if (k.tunable) {
    d["search"] = SearchBoundsText(k.tunable->lo, k.tunable->hi,
                                   k.tunable->scale, k.type == "integer");
    d["applies"] = k.applies;
    d["condition"] = k.condition;
  }
  return d;
}

}  // namespace

void BindConfig(py::module_& m) {
  py::class_<Config>(m, "Config")
      .def(py::init<>())
      .def("copy", [](const Config& c) { return Config(c); })
      .def("apply_setting",
           [](Config& c, const std::string& assignment) {
             ThrowIfError(ApplySetting(assignment, c));
           })
      .def("apply_file",
           [](Config& c, const std::string& path) {
             ThrowIfError(ApplyTomlFile(path, c));
           })
      .def("apply_text",
           [](Config& c, const std::string& text, const std::string& source) {
             ThrowIfError(ApplyTomlText(text, source, c));
           })
      .def("validate", [](const Config& c) { ThrowIfError(c.Validate()); })
      .def("dump", &DumpConfigToml)
      .def("get", &GetValue, py::arg("key"))
      .def("keys", [](const Config& c) {
        py::list keys;
        for (const ConfigKey& k : ListConfigKeys(c)) keys.append(KeyDict(k));
        return keys;
      });
  m.def(
      "tuning_space",
      [](const Config& config) {
        TuningPlan plan;
        ThrowIfError(PlanTuning(config, plan));
        py::list out;
        for (const Parameter& p : plan.space.parameters()) {
          out.append(py::make_tuple(
              p.key, p.lo, p.hi,
              std::string(kSearchScaleNames[static_cast<int>(p.scale)]),
              p.integer));
        }
        return out;
      },
      py::arg("config"));
}

}  // namespace avoidlab::python
