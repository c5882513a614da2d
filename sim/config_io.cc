#include "sim/config_io.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "sim/toml_type_name.h"

namespace avoidlab {
namespace {

std::string JoinKey(const std::vector<std::string>& path,
                    std::string_view name) {
  std::string key;
  for (const auto& p : path) key += p + ".";
  return key + std::string(name);
}

std::string JoinChoices(std::span<const std::string_view> choices) {
  std::string out;
  for (auto c : choices) {
    if (!out.empty()) out += " | ";
    out += c;
  }
  return out;
}

// Reads the described fields from a TOML table; records every known key so
// the rest of the table can be checked for unknown keys afterwards.
class TomlReadVisitor final : public FieldVisitor {
 public:
  TomlReadVisitor(const toml::table& root, std::string_view source)
      : current_(&root), source_(source) {}

  void Section(std::string_view name, std::string_view,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen&) override {
    known_.insert(JoinKey(path_, name));
    const toml::node* node = current_ ? current_->get(name) : nullptr;
    if (node && !node->is_table()) {
      Fail(*node, fmt::format("{}: expected a table, got {}",
                              JoinKey(path_, name), TomlTypeName(*node)));
      return;
    }
    const toml::table* saved = current_;
    current_ = node ? node->as_table() : nullptr;
    path_.emplace_back(name);
    fields(*this);
    path_.pop_back();
    current_ = saved;
  }

  void Real(const RealField& field, double& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    double x;
    if (auto i = node->as_integer()) {
      x = static_cast<double>(i->get());
    } else if (auto f = node->as_floating_point()) {
      x = f->get();
    } else {
      Fail(*node, fmt::format("{}: expected a number, got {}; allowed "
                              "range {}",
                              Key(field.name), TomlTypeName(*node),
                              field.range.ToString()));
      return;
    }
    if (std::isnan(x)) {
      Fail(*node, fmt::format("{}: value is NaN; allowed range {}",
                              Key(field.name), field.range.ToString()));
    } else if (!field.range.Contains(x)) {
      Fail(*node,
           fmt::format("{}: value {} is out of range; allowed range {}",
                       Key(field.name), FormatReal(x), field.range.ToString()));
    } else {
      value = x;
    }
  }

  void Integer(const IntegerField& field, long long& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto i = node->as_integer();
    if (!i) {
      Fail(*node, fmt::format("{}: expected an integer, got {}; allowed range "
                              "[{}, {}]",
                              Key(field.name), TomlTypeName(*node), field.lo,
                              field.hi));
      return;
    }
    const long long x = i->get();
    if (x < field.lo || x > field.hi) {
      Fail(*node, fmt::format("{}: value {} is out of range; allowed range "
                              "[{}, {}]",
                              Key(field.name), x, field.lo, field.hi));
      return;
    }
    value = x;
  }

  void Boolean(const BooleanField& field, bool& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto b = node->as_boolean();
    if (!b) {
      Fail(*node, fmt::format("{}: expected true or false, got {}",
                              Key(field.name), TomlTypeName(*node)));
      return;
    }
    value = b->get();
  }

  void Choice(const ChoiceField& field, int& index) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto s = node->as_string();
    if (!s) {
      Fail(*node, fmt::format("{}: expected a string, got {}; allowed: {}",
                              Key(field.name), TomlTypeName(*node),
                              JoinChoices(field.choices)));
      return;
    }
    for (std::size_t i = 0; i < field.choices.size(); ++i) {
      if (field.choices[i] == s->get()) {
        index = static_cast<int>(i);
        return;
      }
    }
    Fail(*node,
         fmt::format("{}: \"{}\" is not allowed; allowed: {}", Key(field.name),
                     s->get(), JoinChoices(field.choices)));
  }

  void Text(const TextField& field, std::string& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto s = node->as_string();
    if (!s) {
      Fail(*node, fmt::format("{}: expected a string, got {}", Key(field.name),
                              TomlTypeName(*node)));
      return;
    }
    value = s->get();
  }

  void TextList(const TextListField& field,
                std::vector<std::string>& value) override {
    const toml::node* node = Find(field.name);
    if (!node) return;
    auto array = node->as_array();
    if (!array) {
      Fail(*node, fmt::format("{}: expected an array of strings, got {}",
                              Key(field.name), TomlTypeName(*node)));
      return;
    }
    std::vector<std::string> items;
    for (const toml::node& item : *array) {
      auto s = item.as_string();
      if (!s) {
        Fail(item, fmt::format("{}: expected an array of strings, got an "
                               "element that is {}",
                               Key(field.name), TomlTypeName(item)));
        return;
      }
      items.push_back(s->get());
    }
    value = std::move(items);
  }

  // [<section>.bounds] <key.path> = { lo = .., hi = .., scale = ".." }: the
  // nested tables down to a record of lo / hi / scale name the key path.
  void BoundsTable(const BoundsTableField& field,
                   BoundsOverrides& value) override {
    const toml::node* node = Find(field.name);
    opaque_.insert(Key(field.name));
    if (!node) return;
    if (!node->is_table()) {
      Fail(*node, fmt::format("{}: expected a table of key paths, got {}",
                              Key(field.name), TomlTypeName(*node)));
      return;
    }
    BoundsOverrides merged = value;
    ReadBounds(*node->as_table(), Key(field.name), "", merged);
    if (error_.ok()) value = std::move(merged);
  }

  // After the walk: the first key of the document that no field claims.
  void CheckUnknownKeys(const toml::table& table, const std::string& prefix) {
    for (auto&& [k, node] : table) {
      if (!error_.ok()) return;
      const std::string key = prefix + std::string(k.str());
      if (!known_.contains(key)) {
        Fail(node, fmt::format("unknown key '{}'", key));
        return;
      }
      if (opaque_.contains(key)) continue;
      if (auto sub = node.as_table()) CheckUnknownKeys(*sub, key + ".");
    }
  }

  const Status& error() const { return error_; }

 private:
  const toml::node* Find(std::string_view name) {
    known_.insert(Key(name));
    if (!error_.ok() || !current_) return nullptr;
    return current_->get(name);
  }
  std::string Key(std::string_view name) const { return JoinKey(path_, name); }
  void Fail(const toml::node& node, std::string message) {
    if (!error_.ok()) return;
    const auto line = node.source().begin.line;
    error_ = Status::Error(
        line > 0 ? fmt::format("{}:{}: {}", source_, line, message)
                 : fmt::format("{}: {}", source_, message));
  }

  void ReadBounds(const toml::table& table, const std::string& field_key,
                  const std::string& prefix, BoundsOverrides& out) {
    static constexpr std::array<std::string_view, 3> kRecordKeys = {"lo", "hi",
                                                                    "scale"};
    const bool record =
        table.contains("lo") || table.contains("hi") || table.contains("scale");
    if (!record) {
      if (table.empty() && !prefix.empty()) {
        Fail(table, fmt::format("{}.{}: empty table; expected lo, hi or scale",
                                field_key, prefix));
      }
      for (auto&& [k, node] : table) {
        if (!error_.ok()) return;
        const std::string key = prefix.empty()
                                    ? std::string(k.str())
                                    : prefix + "." + std::string(k.str());
        if (!node.is_table()) {
          Fail(node, fmt::format("{}.{}: expected lo, hi or scale (or the "
                                 "table of a longer key path), got {}",
                                 field_key, key, TomlTypeName(node)));
          return;
        }
        ReadBounds(*node.as_table(), field_key, key, out);
      }
      return;
    }
    BoundsOverride& entry = out[prefix];
    for (auto&& [k, node] : table) {
      if (!error_.ok()) return;
      const std::string at =
          fmt::format("{}.{}.{}", field_key, prefix, k.str());
      if (std::find(kRecordKeys.begin(), kRecordKeys.end(), k.str()) ==
          kRecordKeys.end()) {
        Fail(node,
             fmt::format("unknown key '{}' (expected lo, hi, scale)", at));
        return;
      }
      if (k.str() == "scale") {
        auto s = node.as_string();
        const std::string text = s ? s->get() : std::string();
        if (text == "linear") {
          entry.scale = SearchScale::kLinear;
        } else if (text == "log") {
          entry.scale = SearchScale::kLog;
        } else {
          Fail(node, fmt::format("{}: expected \"linear\" or \"log\"", at));
        }
        continue;
      }
      double x;
      if (auto i = node.as_integer()) {
        x = static_cast<double>(i->get());
      } else if (auto f = node.as_floating_point()) {
        x = f->get();
      } else {
        Fail(node, fmt::format("{}: expected a number, got {}", at,
                               TomlTypeName(node)));
        return;
      }
      if (std::isnan(x)) {
        Fail(node, fmt::format("{}: value is NaN", at));
        return;
      }
      (k.str() == "lo" ? entry.lo : entry.hi) = x;
    }
  }

  const toml::table* current_;
  std::string source_;
  std::vector<std::string> path_;
  std::set<std::string> known_;
  std::set<std::string> opaque_;  // keys whose sub-tables are data
  Status error_;
};

Status ApplyTable(const toml::table& table, std::string_view source,
                  Config& config) {
  Config candidate = config;
  TomlReadVisitor reader(table, source);
  candidate.DescribeFields(reader);
  reader.CheckUnknownKeys(table, "");
  if (!reader.error().ok()) return reader.error();
  config = candidate;
  return Status::Ok();
}

std::string TomlString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string TomlStringList(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i ? ", " : "") + TomlString(items[i]);
  }
  return out + "]";
}

std::string TomlBounds(const BoundsOverrides& bounds) {
  std::string out = "{";
  bool first_key = true;
  for (const auto& [key, b] : bounds) {
    std::string inner;
    auto add = [&inner](const std::string& item) {
      inner += (inner.empty() ? " " : ", ") + item;
    };
    if (b.lo) add("lo = " + FormatReal(*b.lo));
    if (b.hi) add("hi = " + FormatReal(*b.hi));
    if (b.scale) {
      add("scale = " +
          TomlString(kSearchScaleNames[static_cast<int>(*b.scale)]));
    }
    out += fmt::format("{} {} = {{{} }}", first_key ? "" : ",", key, inner);
    first_key = false;
  }
  return out + (bounds.empty() ? "}" : " }");
}

// Walks the fields and calls `emit` with the key, its TOML value text and
// the field's metadata, including whether a tunable applies to this config
// (every enclosing section's condition and the field's own hold).
class FlatVisitor final : public FieldVisitor {
 public:
  using Emit = std::function<void(const ConfigKey&)>;
  using OnSection =
      std::function<void(const std::string& key, std::string_view doc)>;
  FlatVisitor(Emit emit, OnSection on_section)
      : emit_(std::move(emit)), on_section_(std::move(on_section)) {}

  void Section(std::string_view name, std::string_view doc,
               const std::function<void(FieldVisitor&)>& fields,
               const AppliesWhen& when) override {
    if (on_section_) on_section_(JoinKey(path_, name), doc);
    path_.emplace_back(name);
    conditions_.push_back(&when);
    fields(*this);
    conditions_.pop_back();
    path_.pop_back();
  }
  void Real(const RealField& f, double& value) override {
    ConfigKey k{JoinKey(path_, f.name),
                "real",
                FormatReal(value),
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
  void BoundsTable(const BoundsTableField& f, BoundsOverrides& value) override {
    emit_({JoinKey(path_, f.name), "bounds table", TomlBounds(value),
           "key.path = { lo, hi, scale }", "", std::string(f.doc)});
  }

 private:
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
  OnSection on_section_;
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

 private:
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

Status ApplyTomlText(std::string_view text, std::string_view source,
                     Config& config) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    return Status::Error(fmt::format("{}:{}: TOML syntax error: {}", source,
                                     e.source().begin.line, e.description()));
  }
  return ApplyTable(table, source, config);
}

Status ApplyTomlFile(const std::string& path, Config& config) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return Status::Error(fmt::format("{}: cannot open config file", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ApplyTomlText(buffer.str(), path, config);
}

Status ApplySetting(std::string_view assignment, Config& config) {
  const auto eq = assignment.find('=');
  const std::string source = fmt::format("--set {}", assignment);
  if (eq == std::string_view::npos || eq == 0) {
    return Status::Error(fmt::format("{}: expected key.path=value", source));
  }
  const std::string key(assignment.substr(0, eq));
  const std::string value(assignment.substr(eq + 1));
  for (char c : key) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
          c == '.')) {
      return Status::Error(fmt::format("{}: invalid key '{}'", source, key));
    }
  }
  toml::table table;
  try {
    table = toml::parse(key + " = " + value, source);
  } catch (const toml::parse_error&) {
    // A bare word is taken as a string: --set guidance.law=ngg.
    try {
      table = toml::parse(key + " = " + TomlString(value), source);
    } catch (const toml::parse_error& e) {
      return Status::Error(
          fmt::format("{}: cannot parse value: {}", source, e.description()));
    }
  }
  return ApplyTable(table, source, config);
}

std::string DumpConfigToml(const Config& config) {
  Config copy = config;
  std::string out =
      "# avoidlab configuration (every key; feed back with --config)\n";
  std::string section;
  FlatVisitor visitor(
      [&](const ConfigKey& k) {
        std::string note =
            k.unit.empty() ? k.allowed : k.allowed + ", " + k.unit;
        out += fmt::format("# {} ({})\n{} = {}\n", k.doc, note, LeafName(k.key),
                           k.default_value);
      },
      [&](const std::string& key, std::string_view doc) {
        out += fmt::format("\n[{}]\n# {}\n", key, doc);
      });
  copy.DescribeFields(visitor);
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
  FlatVisitor visitor([&](const ConfigKey& k) { keys.push_back(k); }, nullptr);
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
