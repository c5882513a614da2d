#include "sim/config_io.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <toml++/toml.h>

namespace avoidlab {
namespace {

std::string JoinKey(const std::vector<std::string>& path,
                    std::string_view name) {
  std::string key;
  for (const auto& p : path) key += p + ".";
  return key + std::string(name);
}

std::string_view TypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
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
               const std::function<void(FieldVisitor&)>& fields) override {
    known_.insert(JoinKey(path_, name));
    const toml::node* node = current_ ? current_->get(name) : nullptr;
    if (node && !node->is_table()) {
      Fail(*node, fmt::format("{}: expected a table, got {}",
                              JoinKey(path_, name), TypeName(*node)));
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
                              Key(field.name), TypeName(*node),
                              field.range.ToString()));
      return;
    }
    if (std::isnan(x)) {
      Fail(*node, fmt::format("{}: value is NaN; allowed range {}",
                              Key(field.name), field.range.ToString()));
    } else if (!field.range.Contains(x)) {
      Fail(*node, fmt::format("{}: value {} is out of range; allowed range {}",
                              Key(field.name), FormatReal(x),
                              field.range.ToString()));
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
                              Key(field.name), TypeName(*node), field.lo,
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
                              Key(field.name), TypeName(*node)));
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
                              Key(field.name), TypeName(*node),
                              JoinChoices(field.choices)));
      return;
    }
    for (std::size_t i = 0; i < field.choices.size(); ++i) {
      if (field.choices[i] == s->get()) {
        index = static_cast<int>(i);
        return;
      }
    }
    Fail(*node, fmt::format("{}: \"{}\" is not allowed; allowed: {}",
                            Key(field.name), s->get(),
                            JoinChoices(field.choices)));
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
    error_ = Status::Error(line > 0 ? fmt::format("{}:{}: {}", source_, line,
                                                  message)
                                    : fmt::format("{}: {}", source_, message));
  }

  const toml::table* current_;
  std::string source_;
  std::vector<std::string> path_;
  std::set<std::string> known_;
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

// Walks the fields and calls `emit` with the key, its TOML value text and
// the field's metadata.
class FlatVisitor final : public FieldVisitor {
 public:
  using Emit = std::function<void(const ConfigKey&)>;
  using OnSection =
      std::function<void(const std::string& key, std::string_view doc)>;
  FlatVisitor(Emit emit, OnSection on_section)
      : emit_(std::move(emit)), on_section_(std::move(on_section)) {}

  void Section(std::string_view name, std::string_view doc,
               const std::function<void(FieldVisitor&)>& fields) override {
    if (on_section_) on_section_(JoinKey(path_, name), doc);
    path_.emplace_back(name);
    fields(*this);
    path_.pop_back();
  }
  void Real(const RealField& f, double& value) override {
    emit_({JoinKey(path_, f.name), "real", FormatReal(value),
           f.range.ToString(), std::string(f.unit), std::string(f.doc),
           f.tunable});
  }
  void Integer(const IntegerField& f, long long& value) override {
    emit_({JoinKey(path_, f.name), "integer", std::to_string(value),
           fmt::format("[{}, {}]", f.lo, f.hi), "", std::string(f.doc),
           false});
  }
  void Boolean(const BooleanField& f, bool& value) override {
    emit_({JoinKey(path_, f.name), "boolean", value ? "true" : "false",
           "true | false", "", std::string(f.doc), false});
  }
  void Choice(const ChoiceField& f, int& index) override {
    emit_({JoinKey(path_, f.name), "choice",
           TomlString(f.choices[static_cast<std::size_t>(index)]),
           JoinChoices(f.choices), "", std::string(f.doc), false});
  }

 private:
  Emit emit_;
  OnSection on_section_;
  std::vector<std::string> path_;
};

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
  if (!in) return Status::Error(fmt::format("{}: cannot open config file", path));
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ApplyTomlText(buffer.str(), path, config);
}

Status ApplySetting(std::string_view assignment, Config& config) {
  const auto eq = assignment.find('=');
  const std::string source = fmt::format("--set {}", assignment);
  if (eq == std::string_view::npos || eq == 0) {
    return Status::Error(
        fmt::format("{}: expected key.path=value", source));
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
        std::string note = k.unit.empty() ? k.allowed
                                          : k.allowed + ", " + k.unit;
        out += fmt::format("# {} ({})\n{} = {}\n", k.doc, note,
                           LeafName(k.key), k.default_value);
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
  FlatVisitor visitor(
      [&](const ConfigKey& k) {
        nlohmann::json* node = &root;
        std::string_view rest = k.key;
        for (auto dot = rest.find('.'); dot != std::string_view::npos;
             dot = rest.find('.')) {
          node = &(*node)[std::string(rest.substr(0, dot))];
          rest.remove_prefix(dot + 1);
        }
        nlohmann::json& leaf = (*node)[std::string(rest)];
        if (k.type == "real") {
          leaf = std::stod(k.default_value);
        } else if (k.type == "integer") {
          leaf = std::stoll(k.default_value);
        } else if (k.type == "boolean") {
          leaf = k.default_value == "true";
        } else {
          leaf = k.default_value.substr(1, k.default_value.size() - 2);
        }
      },
      nullptr);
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
    for (char c : k.doc) doc += c == '|' ? std::string("\\|") : std::string(1, c);
    out += fmt::format("| `{}` | `{}` | {} | {} | {}{} |\n", k.key,
                       k.default_value, allowed, k.unit, doc,
                       k.tunable ? " *(tunable)*" : "");
  }
  return out;
}

}  // namespace avoidlab
