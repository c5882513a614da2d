#include "avoidlab/config/config_io.h"

// The writing half of config/config_io.h: the resolved config as TOML
// (config --dump), as JSON (manifest.json), as the list of keys and its
// Markdown table (config --keys).

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "avoidlab/config/toml_text.h"

namespace avoidlab {
namespace {

// Walks the fields and calls `emit` with the key, its TOML value text and
// the field's metadata, including whether a tunable applies to this config
// (every enclosing section's condition and the field's own hold).
//
// Lists of tables: with `open` / `close` (the dump) every element is walked
// under the list's own key, bracketed like a section (`element` = true);
// without them (the key listing) the list is one key, its value an array of
// inline tables, followed by the keys of a default element, named once as
// "compare.variant[].name".
class FlatVisitor final : public FieldVisitor {
 public:
  using Emit = std::function<void(const ConfigKey&)>;
  using Open = std::function<void(const std::string& key, std::string_view doc,
                                  bool element)>;
  using Close = std::function<void()>;
  FlatVisitor(Emit emit, Open open, Close close)
      : emit_(std::move(emit)),
        open_(std::move(open)),
        close_(std::move(close)) {}

  void Section(std::string_view name, std::string_view doc,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen& when) override {
    if (open_) open_(JoinKey(path_, name), doc, false);
    path_.emplace_back(name);
    conditions_.push_back(&when);
    fields(*this);
    conditions_.pop_back();
    path_.pop_back();
    if (close_) close_();
  }
  void Real(const RealField& f, double& value) override {
    ConfigKey k{JoinKey(path_, f.name),
                "real",
                TomlReal(value),
                f.range.ToString(),
                std::string(f.unit),
                std::string(f.doc),
                f.range};
    AddTunable(k, f.tunable, f.when);
    emit_(k);
  }
  void Integer(const IntegerField& f, long long& value) override {
    ConfigKey k{JoinKey(path_, f.name),
                "integer",
                std::to_string(value),
                fmt::format("[{}, {}]", f.lo, f.hi),
                "",
                std::string(f.doc),
                Closed(static_cast<double>(f.lo), static_cast<double>(f.hi))};
    AddTunable(k, f.tunable, f.when);
    emit_(k);
  }
  void Boolean(const BooleanField& f, bool& value) override {
    emit_({JoinKey(path_, f.name), "boolean", value ? "true" : "false",
           "true | false", "", std::string(f.doc)});
  }
  void Choice(const ChoiceField& f, int& index) override {
    emit_({JoinKey(path_, f.name), "choice",
           TomlString(f.choices[static_cast<std::size_t>(index)]),
           JoinChoices(f.choices), "", std::string(f.doc)});
  }
  void Text(const TextField& f, std::string& value) override {
    emit_({JoinKey(path_, f.name), "text", TomlString(value), "string", "",
           std::string(f.doc)});
  }
  void TextList(const TextListField& f,
                std::vector<std::string>& value) override {
    emit_({JoinKey(path_, f.name), "text list", TomlStringList(value),
           "array of strings", "", std::string(f.doc)});
  }
  void IntegerList(const IntegerListField& f,
                   std::vector<long long>& value) override {
    emit_({JoinKey(path_, f.name), "integer list", TomlIntegerList(value),
           fmt::format("array of integers in [{}, {}]", f.lo, f.hi), "",
           std::string(f.doc)});
  }
  void RealList(const RealListField& f, std::vector<double>& value) override {
    emit_({JoinKey(path_, f.name), "real list", TomlRealList(value),
           "array of reals in " + f.range.ToString(), "", std::string(f.doc)});
  }
  void BoundsTable(const BoundsTableField& f, BoundsOverrides& value) override {
    emit_({JoinKey(path_, f.name), "bounds table", TomlBounds(value),
           "key.path = { lo, hi, scale }", "", std::string(f.doc)});
  }
  void SettingsTable(const SettingsTableField& f, Settings& value) override {
    emit_({JoinKey(path_, f.name), "settings table", TomlSettings(value),
           "\"key.path\" = value", "", std::string(f.doc)});
  }
  void TableList(const TableListField& f, TableListAccess& list) override {
    const std::string key = JoinKey(path_, f.name);
    emit_({key, "table list", InlineTables(list),
           fmt::format("[[{}]] tables", key), "", std::string(f.doc)});
    if (open_) {
      for (std::size_t i = 0; i < list.Size(); ++i) {
        open_(key, f.doc, true);
        path_.emplace_back(f.name);
        list.DescribeElement(i, *this);
        path_.pop_back();
        if (close_) close_();
      }
    } else if (list_defaults_) {
      path_.push_back(std::string(f.name) + "[]");
      list.DescribeDefault(*this);
      path_.pop_back();
    }
  }

 private:
  // [{ name = "a", set = { "guidance.law" = "ngg" } }, ...]: keys relative
  // to the element (a sub-section's as dotted keys).
  static std::string InlineTables(TableListAccess& list) {
    std::string out = "[";
    for (std::size_t i = 0; i < list.Size(); ++i) {
      std::string inner;
      FlatVisitor element(
          [&inner](const ConfigKey& k) {
            inner += fmt::format("{}{} = {}", inner.empty() ? " " : ", ", k.key,
                                 k.default_value);
          },
          nullptr, nullptr);
      element.list_defaults_ = false;
      list.DescribeElement(i, element);
      out += fmt::format("{}{{{}{}}}", i ? ", " : "", inner,
                         inner.empty() ? "" : " ");
    }
    return out + "]";
  }

  void AddTunable(ConfigKey& k, const std::optional<Tunable>& tunable,
                  const AppliesWhen& when) {
    if (!tunable) return;
    k.tunable = tunable;
    std::vector<const AppliesWhen*> all = conditions_;
    all.push_back(&when);
    for (const AppliesWhen* c : all) {
      if (!c->Holds()) k.applies = false;
      if (c->description.empty()) continue;
      if (!k.condition.empty()) k.condition += " and ";
      k.condition += c->description;
    }
  }

  Emit emit_;
  Open open_;
  Close close_;
  bool list_defaults_ = true;  // list a default element's keys
  std::vector<std::string> path_;
  std::vector<const AppliesWhen*> conditions_;
};

// Builds the config as a JSON object from the typed values (no text round
// trip, so every value validation accepted is written as it is).
class JsonVisitor final : public FieldVisitor {
 public:
  explicit JsonVisitor(nlohmann::json& root) { nodes_.push_back(&root); }

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    nlohmann::json& sub = Leaf(name);
    sub = nlohmann::json::object();
    nodes_.push_back(&sub);
    fields(*this);
    nodes_.pop_back();
  }
  void Real(const RealField& f, double& value) override {
    Leaf(f.name) = value;
  }
  void Integer(const IntegerField& f, long long& value) override {
    Leaf(f.name) = value;
  }
  void Boolean(const BooleanField& f, bool& value) override {
    Leaf(f.name) = value;
  }
  void Choice(const ChoiceField& f, int& index) override {
    Leaf(f.name) = std::string(f.choices[static_cast<std::size_t>(index)]);
  }
  void Text(const TextField& f, std::string& value) override {
    Leaf(f.name) = value;
  }
  void TextList(const TextListField& f,
                std::vector<std::string>& value) override {
    Leaf(f.name) = value;
  }
  void IntegerList(const IntegerListField& f,
                   std::vector<long long>& value) override {
    Leaf(f.name) = value;
  }
  void RealList(const RealListField& f, std::vector<double>& value) override {
    Leaf(f.name) = value;
  }
  void BoundsTable(const BoundsTableField& f, BoundsOverrides& value) override {
    nlohmann::json table = nlohmann::json::object();
    for (const auto& [key, b] : value) {
      nlohmann::json entry = nlohmann::json::object();
      if (b.lo) entry["lo"] = *b.lo;
      if (b.hi) entry["hi"] = *b.hi;
      if (b.scale) {
        entry["scale"] =
            std::string(kSearchScaleNames[static_cast<int>(*b.scale)]);
      }
      table[key] = entry;
    }
    Leaf(f.name) = table;
  }
  // [{"key": "guidance.law", "value": "ngg"}, ...] in the order written; a
  // value that is not a finite TOML scalar stays its text.
  void SettingsTable(const SettingsTableField& f, Settings& value) override {
    nlohmann::json list = nlohmann::json::array();
    for (const Setting& s : value) {
      list.push_back({{"key", s.key}, {"value", ScalarJson(s.value)}});
    }
    Leaf(f.name) = list;
  }
  void TableList(const TableListField& f, TableListAccess& list) override {
    nlohmann::json& array = Leaf(f.name);
    array = nlohmann::json::array();
    for (std::size_t i = 0; i < list.Size(); ++i) {
      array.push_back(nlohmann::json::object());
      nodes_.push_back(&array.back());
      list.DescribeElement(i, *this);
      nodes_.pop_back();
    }
  }

 private:
  static nlohmann::json ScalarJson(const std::string& text) {
    const std::optional<toml::table> table = ParseScalarText(text);
    if (!table) return text;
    const toml::node& v = *table->get("v");
    if (auto s = v.as_string()) return s->get();
    if (auto i = v.as_integer()) return i->get();
    if (auto b = v.as_boolean()) return b->get();
    if (auto d = v.as_floating_point(); d && std::isfinite(d->get())) {
      return d->get();
    }
    return text;
  }
  nlohmann::json& Leaf(std::string_view name) {
    return (*nodes_.back())[std::string(name)];
  }
  std::vector<nlohmann::json*> nodes_;
};

// " *(tunable: log [1e-08, 0.1], when a track uses spherical_ekf)*".
std::string TunableNote(const ConfigKey& k) {
  if (!k.tunable) return "";
  const Tunable& t = *k.tunable;
  return fmt::format(" *(tunable{}: {}{})*",
                     t.in_default_space ? "" : " on request",
                     SearchBoundsText(t.lo, t.hi, t.scale, k.type == "integer"),
                     k.condition.empty() ? "" : ", when " + k.condition);
}

std::string LeafName(const std::string& key) {
  return key.substr(key.rfind('.') + 1);
}

}  // namespace

std::string DumpConfigToml(const Config& config) {
  Config copy = config;
  // One block per table header, in the order the tables open; a key goes to
  // the block of the innermost open table, so it lands under its own header
  // even when declared after a sub-table.
  std::vector<std::string> blocks = {
      "# avoidlab configuration (every key; feed back with --config)\n"};
  std::vector<std::size_t> open = {0};
  FlatVisitor visitor(
      [&](const ConfigKey& k) {
        std::string& out = blocks[open.back()];
        if (k.type == "table list" && k.default_value != "[]") {
          out += fmt::format("# {} (the [[{}]] tables below)\n", k.doc, k.key);
          return;
        }
        std::string note =
            k.unit.empty() ? k.allowed : k.allowed + ", " + k.unit;
        out += fmt::format("# {} ({})\n{} = {}\n", k.doc, note, LeafName(k.key),
                           k.default_value);
      },
      [&](const std::string& key, std::string_view doc, bool element) {
        open.push_back(blocks.size());
        blocks.push_back(element ? fmt::format("\n[[{}]]\n# {}\n", key, doc)
                                 : fmt::format("\n[{}]\n# {}\n", key, doc));
      },
      [&] { open.pop_back(); });
  copy.DescribeFields(visitor);
  std::string out;
  for (const std::string& block : blocks) out += block;
  return out;
}

nlohmann::json ConfigToJson(const Config& config) {
  Config copy = config;
  nlohmann::json root = nlohmann::json::object();
  JsonVisitor visitor(root);
  copy.DescribeFields(visitor);
  return root;
}

std::vector<ConfigKey> ListConfigKeys(const Config& config) {
  Config copy = config;
  std::vector<ConfigKey> keys;
  FlatVisitor visitor([&](const ConfigKey& k) { keys.push_back(k); }, nullptr,
                      nullptr);
  copy.DescribeFields(visitor);
  return keys;
}

std::string ConfigKeysMarkdown(const Config& config) {
  std::string out =
      "| key | default | allowed | unit | meaning |\n"
      "| --- | --- | --- | --- | --- |\n";
  for (const ConfigKey& k : ListConfigKeys(config)) {
    std::string allowed = k.allowed;
    for (auto pos = allowed.find(" | "); pos != std::string::npos;
         pos = allowed.find(" | ")) {
      allowed.replace(pos, 3, ", ");
    }
    std::string doc;  // a '|' would end the Markdown cell
    for (char c : k.doc)
      doc += c == '|' ? std::string("\\|") : std::string(1, c);
    out += fmt::format("| `{}` | `{}` | {} | {} | {}{} |\n", k.key,
                       k.default_value, allowed, k.unit, doc, TunableNote(k));
  }
  return out;
}

}  // namespace avoidlab
