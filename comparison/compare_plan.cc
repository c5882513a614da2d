#include "comparison/compare_plan.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "config/config_io.h"
#include "config/toml_type_name.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

std::string Quoted(std::string_view s) { return fmt::format("\"{}\"", s); }

bool ReadFile(const fs::path& path, std::string& text) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::stringstream buffer;
  buffer << in.rdbuf();
  text = buffer.str();
  return true;
}

// A TOML basic string: the value of a --set assignment.
std::string TomlBasicString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (u < 0x20 || u == 0x7f) {
          out += fmt::format("\\u{:04X}", u);
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// The TOML text of a scalar set value; nullopt for arrays, tables, dates.
std::optional<std::string> ScalarText(const toml::node& node) {
  if (auto s = node.as_string()) return TomlBasicString(s->get());
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  if (auto f = node.as_floating_point()) {
    std::string text = FormatReal(f->get());
    // Keep it a float ("20" would read as an integer).
    if (text.find_first_not_of("+-0123456789") == std::string::npos) {
      text += ".0";
    }
    return text;
  }
  return std::nullopt;
}

// ApplySetting names its source "--set key=value" and the key again; both
// are already in the plan's key path.
std::string SettingMessage(const std::string& reason,
                           const std::string& assignment,
                           const std::string& key) {
  std::string_view rest = reason;
  const std::string source = "--set " + assignment;
  if (!rest.starts_with(source)) return reason;
  rest.remove_prefix(source.size());
  if (rest.starts_with(":")) {
    const auto digits = rest.find_first_not_of("0123456789", 1);
    if (digits != std::string_view::npos && digits > 1 &&
        rest.substr(digits).starts_with(": ")) {
      rest.remove_prefix(digits);
    }
  }
  if (!rest.starts_with(": ")) return reason;
  rest.remove_prefix(2);
  if (rest.starts_with(key + ": ")) rest.remove_prefix(key.size() + 2);
  return std::string(rest);
}

void MarkLines(const toml::source_region& region, std::vector<bool>& drop) {
  const std::size_t begin = region.begin.line;
  const std::size_t end = std::max<std::size_t>(region.end.line, begin);
  for (std::size_t line = begin; line >= 1 && line <= end; ++line) {
    if (line <= drop.size()) drop[line - 1] = true;
  }
}

void MarkNode(const toml::node& node, std::vector<bool>& drop) {
  MarkLines(node.source(), drop);
  if (auto table = node.as_table()) {
    for (auto&& [key, value] : *table) {
      MarkLines(key.source(), drop);
      MarkNode(value, drop);
    }
  } else if (auto array = node.as_array()) {
    for (const toml::node& item : *array) MarkNode(item, drop);
  }
}

// The document without its compare table, as TOML text for ApplyTomlText:
// the file with the lines of [compare] blanked, so messages keep the file's
// line numbers; if that does not read back as `rest`, `rest` printed.
std::string BaseText(std::string_view text, const toml::table& doc,
                     const toml::table& rest) {
  std::vector<std::string_view> lines;
  for (std::size_t start = 0;;) {
    const auto end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  std::vector<bool> drop(lines.size(), false);
  for (auto&& [key, value] : doc) {
    if (key.str() != "compare") continue;
    MarkLines(key.source(), drop);
    MarkNode(value, drop);
  }
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!drop[i]) out += lines[i];
    if (i + 1 < lines.size()) out += '\n';
  }
  try {
    if (toml::parse(out) == rest) return out;
  } catch (const toml::parse_error&) {
  }
  std::ostringstream printed;
  printed << rest;
  return printed.str();
}

// The reader of the [compare] section: typed access to its keys with errors
// "FILE:LINE: key: message".
class PlanParser {
 public:
  explicit PlanParser(std::string source) : source_(std::move(source)) {}

  // "FILE:LINE: message" at the node's line.
  Status FailAt(const toml::node& at, std::string_view message) const {
    const auto line = at.source().begin.line;
    return Status::Error(line > 0
                             ? fmt::format("{}:{}: {}", source_, line, message)
                             : fmt::format("{}: {}", source_, message));
  }
  Status Fail(const toml::node& at, std::string_view key,
              std::string_view message) const {
    return FailAt(at, fmt::format("{}: {}", key, message));
  }

  Status CheckKeys(const toml::table& table, std::string_view key,
                   std::initializer_list<std::string_view> known) const {
    for (auto&& [k, node] : table) {
      if (std::find(known.begin(), known.end(), k.str()) != known.end()) {
        continue;
      }
      std::string allowed;
      for (auto name : known) {
        allowed += (allowed.empty() ? "" : ", ") + std::string(name);
      }
      return Fail(node, key,
                  fmt::format("unknown key {} (allowed: {})", Quoted(k.str()),
                              allowed));
    }
    return Status::Ok();
  }

  Status String(const toml::table& table, std::string_view name,
                const std::string& key, std::optional<std::string>& out) const {
    const toml::node* node = table.get(name);
    if (!node) return Status::Ok();
    auto s = node->as_string();
    if (!s) {
      return Fail(
          *node, key,
          fmt::format("expected a string, got {}", TomlTypeName(*node)));
    }
    out = s->get();
    return Status::Ok();
  }

  Status Boolean(const toml::table& table, std::string_view name,
                 const std::string& key, bool& out) const {
    const toml::node* node = table.get(name);
    if (!node) return Status::Ok();
    auto b = node->as_boolean();
    if (!b) {
      return Fail(
          *node, key,
          fmt::format("expected true or false, got {}", TomlTypeName(*node)));
    }
    out = b->get();
    return Status::Ok();
  }

  Status Integer(const toml::table& table, std::string_view name,
                 const std::string& key, long long& out) const {
    const toml::node* node = table.get(name);
    if (!node) return Status::Ok();
    auto i = node->as_integer();
    if (!i) {
      return Fail(
          *node, key,
          fmt::format("expected an integer, got {}", TomlTypeName(*node)));
    }
    out = i->get();
    return Status::Ok();
  }

  Status Number(const toml::table& table, std::string_view name,
                const std::string& key, double& out) const {
    const toml::node* node = table.get(name);
    if (!node) return Status::Ok();
    if (auto i = node->as_integer()) {
      out = static_cast<double>(i->get());
    } else if (auto f = node->as_floating_point()) {
      out = f->get();
    } else {
      return Fail(
          *node, key,
          fmt::format("expected a number, got {}", TomlTypeName(*node)));
    }
    return Status::Ok();
  }

  Status Mode(const toml::table& compare, CompareMode& mode) const {
    std::optional<std::string> name;
    if (Status s = String(compare, "mode", "compare.mode", name); !s.ok()) {
      return s;
    }
    if (!name) return Status::Ok();
    for (std::size_t i = 0; i < kCompareModeNames.size(); ++i) {
      if (kCompareModeNames[i] == *name) {
        mode = static_cast<CompareMode>(i);
        return Status::Ok();
      }
    }
    return Fail(*compare.get("mode"), "compare.mode",
                fmt::format("must be {} | {}, got {}", kCompareModeNames[0],
                            kCompareModeNames[1], Quoted(*name)));
  }

  Status Sequential(const toml::table& compare, SequentialOptions& out) const {
    const toml::node* node = compare.get("sequential");
    if (!node) return Status::Ok();
    const std::string key = "compare.sequential";
    auto table = node->as_table();
    if (!table) {
      return Fail(*node, key,
                  fmt::format("expected a table, got {}", TomlTypeName(*node)));
    }
    if (Status s =
            CheckKeys(*table, key, {"enabled", "batch", "max_runs", "width"});
        !s.ok()) {
      return s;
    }
    SequentialOptions seq;
    for (Status s :
         {Boolean(*table, "enabled", key + ".enabled", seq.enabled),
          Integer(*table, "batch", key + ".batch", seq.batch),
          Integer(*table, "max_runs", key + ".max_runs", seq.max_runs),
          Number(*table, "width", key + ".width", seq.width)}) {
      if (!s.ok()) return s;
    }
    auto at = [&](std::string_view name) -> const toml::node& {
      const toml::node* n = table->get(name);
      return n ? *n : *node;
    };
    if (seq.batch < 1) {
      return Fail(at("batch"), key + ".batch",
                  fmt::format("must be >= 1, got {}", seq.batch));
    }
    if (seq.max_runs < seq.batch) {
      return Fail(at("max_runs"), key + ".max_runs",
                  fmt::format("must be >= {}.batch ({}), got {}", key,
                              seq.batch, seq.max_runs));
    }
    if (!(seq.width > 0.0 && seq.width <= 100.0)) {
      return Fail(
          at("width"), key + ".width",
          fmt::format("must be in (0, 100], got {}", FormatReal(seq.width)));
    }
    out = seq;
    return Status::Ok();
  }

  // One [[compare.variant]] table resolved on top of `base`; `names` holds
  // the names taken so far.
  Status Variant(const toml::table& table, int index, const Config& base,
                 CompareMode mode, std::set<std::string>& names,
                 CompareVariant& out) const {
    const std::string key = fmt::format("compare.variant[{}]", index);
    if (Status s =
            CheckKeys(table, key, {"name", "description", "overlays", "set"});
        !s.ok()) {
      return s;
    }
    CompareVariant variant;
    std::optional<std::string> name, description;
    if (Status s = String(table, "name", key + ".name", name); !s.ok()) {
      return s;
    }
    if (!name) {
      return Fail(table, key + ".name", "required: the variant's name");
    }
    if (!IsValidVariantName(*name)) {
      return Fail(*table.get("name"), key + ".name",
                  fmt::format("{} is not a valid name: use letters, digits "
                              "and _ . - (it names a directory), not . or ..",
                              Quoted(*name)));
    }
    if (names.contains(*name)) {
      return Fail(*table.get("name"), key + ".name",
                  fmt::format("duplicate variant name {}", Quoted(*name)));
    }
    variant.name = *name;
    if (Status s =
            String(table, "description", key + ".description", description);
        !s.ok()) {
      return s;
    }
    variant.description = description.value_or("");

    variant.config = base;
    if (Status s = Overlays(table, key, variant); !s.ok()) return s;
    if (Status s = Sets(table, key, variant); !s.ok()) return s;

    Config& config = variant.config;
    auto unchanged = [&](std::string_view field, std::string from,
                         std::string to) {
      return FailAt(table,
                    fmt::format("all variants run the same runs of the same "
                                "world (common random numbers): {} changes {} "
                                "(from {} to {}); set it outside [compare] "
                                "instead",
                                key, field, from, to));
    };
    if (config.monte_carlo.runs != base.monte_carlo.runs) {
      return unchanged("monte_carlo.runs",
                       std::to_string(base.monte_carlo.runs),
                       std::to_string(config.monte_carlo.runs));
    }
    if (config.monte_carlo.seed != base.monte_carlo.seed) {
      return unchanged("monte_carlo.seed",
                       std::to_string(base.monte_carlo.seed),
                       std::to_string(config.monte_carlo.seed));
    }
    // The world (scenario, camera, truth process noise, UAV, time grid) is
    // the same for every variant, or the noise streams of (object, step)
    // would describe different encounters and the paired tests would pair
    // nothing. Variants change the filter, the track and guidance only.
    {
      const nlohmann::json from = ConfigToJson(base);
      const nlohmann::json to = ConfigToJson(config);
      for (const char* section :
           {"scenario", "camera", "process_noise", "uav"}) {
        for (const auto& [field, value] : from[section].items()) {
          if (to[section][field] != value) {
            return unchanged(fmt::format("{}.{}", section, field), value.dump(),
                             to[section][field].dump());
          }
        }
      }
      for (const char* field : {"dt", "time_limit", "arrival_radius"}) {
        if (to["sim"][field] != from["sim"][field]) {
          return unchanged(fmt::format("sim.{}", field),
                           from["sim"][field].dump(), to["sim"][field].dump());
        }
      }
    }
    if (config.sim.belief != base.sim.belief) {
      auto belief = [](BeliefSource b) {
        return Quoted(kBeliefSourceNames[static_cast<std::size_t>(b)]);
      };
      return FailAt(
          table,
          fmt::format("{} changes sim.belief (from {} to {}); every "
                      "variant flies the same belief, chosen by "
                      "compare.mode",
                      key, belief(base.sim.belief), belief(config.sim.belief)));
    }
    if (mode == CompareMode::kOpenLoop) {
      // Identical trajectories: a failing track freezes (and counts as
      // diverged) instead of ending the flight.
      config.sim.belief = BeliefSource::kTruthWithTracks;
      config.sim.on_track_failure = TrackFailurePolicy::kFreezeTrack;
    }
    if (Status s = config.Validate(); !s.ok()) {
      return Fail(
          table, key,
          fmt::format("variant {}: {}", Quoted(variant.name), s.reason()));
    }
    names.insert(variant.name);
    out = std::move(variant);
    return Status::Ok();
  }

 private:
  Status Overlays(const toml::table& table, const std::string& key,
                  CompareVariant& variant) const {
    const toml::node* node = table.get("overlays");
    if (!node) return Status::Ok();
    auto array = node->as_array();
    if (!array) {
      return Fail(*node, key + ".overlays",
                  fmt::format("expected an array of strings, got {}",
                              TomlTypeName(*node)));
    }
    const fs::path dir = fs::path(source_).parent_path();
    for (std::size_t j = 0; j < array->size(); ++j) {
      const toml::node& item = *array->get(j);
      const std::string at = fmt::format("{}.overlays[{}]", key, j);
      auto s = item.as_string();
      if (!s) {
        return Fail(
            item, at,
            fmt::format("expected a string, got {}", TomlTypeName(item)));
      }
      if (s->get().empty()) return Fail(item, at, "empty path");
      fs::path path(s->get());
      if (path.is_relative()) path = dir / path;
      const std::string resolved = path.lexically_normal().string();
      std::string text;
      if (!ReadFile(resolved, text)) {
        return Fail(
            item, at,
            fmt::format("cannot read overlay file {}", Quoted(resolved)));
      }
      if (Status st = ApplyTomlText(text, resolved, variant.config); !st.ok()) {
        return Fail(item, at, st.reason());
      }
      variant.overlays.push_back(resolved);
    }
    return Status::Ok();
  }

  Status Sets(const toml::table& table, const std::string& key,
              CompareVariant& variant) const {
    const toml::node* node = table.get("set");
    if (!node) return Status::Ok();
    auto sets = node->as_table();
    if (!sets) {
      return Fail(*node, key + ".set",
                  fmt::format("expected a table of \"key.path\" = value, got "
                              "{}",
                              TomlTypeName(*node)));
    }
    // toml++ keeps keys sorted; apply them in the order written.
    std::vector<std::pair<const toml::key*, const toml::node*>> entries;
    for (auto&& [k, v] : *sets) entries.emplace_back(&k, &v);
    std::stable_sort(
        entries.begin(), entries.end(), [](const auto& a, const auto& b) {
          const auto& pa = a.first->source().begin;
          const auto& pb = b.first->source().begin;
          return std::pair(pa.line, pa.column) < std::pair(pb.line, pb.column);
        });
    for (const auto& [k, value] : entries) {
      const std::string setting(k->str());
      const std::string at = key + ".set." + setting;
      const std::optional<std::string> text = ScalarText(*value);
      if (!text) {
        return Fail(*value, at,
                    fmt::format("expected a string, number or boolean, got "
                                "{} (quote a dotted key: \"a.b\" = value; "
                                "put arrays and tables in an overlay)",
                                TomlTypeName(*value)));
      }
      const std::string assignment = setting + "=" + *text;
      if (Status s = ApplySetting(assignment, variant.config); !s.ok()) {
        return Fail(*value, at,
                    SettingMessage(s.reason(), assignment, setting));
      }
      variant.sets.push_back(assignment);
    }
    return Status::Ok();
  }

  std::string source_;
};

// The mode decides the belief of every variant; the base must not say
// otherwise.
Status CheckBaseBelief(const PlanParser& parser, const toml::node& at,
                       CompareMode mode, BeliefSource belief) {
  const std::string name =
      Quoted(kBeliefSourceNames[static_cast<std::size_t>(belief)]);
  if (mode == CompareMode::kClosedLoop && belief != BeliefSource::kEstimated) {
    return parser.Fail(
        at, "compare.mode",
        fmt::format("closed_loop flies every variant on its own estimates, "
                    "but the base config has sim.belief = {}; use mode = "
                    "\"open_loop\" or leave sim.belief at \"estimated\"",
                    name));
  }
  if (mode == CompareMode::kOpenLoop && belief == BeliefSource::kTruth) {
    return parser.Fail(
        at, "compare.mode",
        fmt::format("open_loop runs every variant with sim.belief = "
                    "\"truth_with_tracks\", but the base config has "
                    "sim.belief = {} (no tracks)",
                    name));
  }
  return Status::Ok();
}

}  // namespace

bool IsValidVariantName(std::string_view name) {
  if (name.empty() || name == "." || name == "..") return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
           c == '.' || c == '-';
  });
}

Status LoadComparePlan(const std::string& path,
                       const std::function<Status(Config&)>& customize_base,
                       ComparePlan& plan) {
  std::string text;
  if (!ReadFile(path, text)) {
    return Status::Error(
        fmt::format("{}: cannot open comparison config file", path));
  }
  toml::table doc;
  try {
    doc = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    return Status::Error(fmt::format("{}:{}: TOML syntax error: {}", path,
                                     e.source().begin.line, e.description()));
  }
  const toml::node* compare_node = doc.get("compare");
  if (!compare_node) {
    return Status::Error(fmt::format(
        "{}: compare: no [compare] section; a comparison config is a config "
        "plus [compare] and its [[compare.variant]] tables",
        path));
  }

  ComparePlan result;
  result.source = path;
  const PlanParser parser(path);
  const toml::table* compare = compare_node->as_table();
  if (!compare) {
    return parser.Fail(
        *compare_node, "compare",
        fmt::format("expected a table, got {}", TomlTypeName(*compare_node)));
  }

  toml::table rest = doc;
  rest.erase("compare");
  if (Status s = ApplyTomlText(BaseText(text, doc, rest), path, result.base);
      !s.ok()) {
    return s;
  }
  if (customize_base) {
    if (Status s = customize_base(result.base); !s.ok()) return s;
  }
  if (Status s = result.base.Validate(); !s.ok()) {
    return Status::Error(
        fmt::format("{}: the base config: {}", path, s.reason()));
  }

  if (Status s = parser.CheckKeys(
          *compare, "compare", {"baseline", "mode", "sequential", "variant"});
      !s.ok()) {
    return s;
  }
  if (Status s = parser.Mode(*compare, result.mode); !s.ok()) return s;
  if (Status s = CheckBaseBelief(parser, *compare_node, result.mode,
                                 result.base.sim.belief);
      !s.ok()) {
    return s;
  }
  std::optional<std::string> baseline;
  if (Status s =
          parser.String(*compare, "baseline", "compare.baseline", baseline);
      !s.ok()) {
    return s;
  }
  if (!baseline) {
    return parser.Fail(*compare_node, "compare.baseline",
                       "required: the name of one variant");
  }
  result.baseline = *baseline;
  if (Status s = parser.Sequential(*compare, result.sequential); !s.ok()) {
    return s;
  }

  const toml::node* variants = compare->get("variant");
  if (!variants) {
    return parser.Fail(*compare_node, "compare",
                       "no [[compare.variant]] given");
  }
  const toml::array* array = variants->as_array();
  if (!array) {
    return parser.Fail(*variants, "compare.variant",
                       fmt::format("expected an array of tables "
                                   "([[compare.variant]]), got {}",
                                   TomlTypeName(*variants)));
  }
  if (array->empty()) {
    return parser.Fail(*variants, "compare", "no [[compare.variant]] given");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < array->size(); ++i) {
    const toml::node& item = *array->get(i);
    const int index = static_cast<int>(i);
    auto table = item.as_table();
    if (!table) {
      return parser.Fail(
          item, fmt::format("compare.variant[{}]", index),
          fmt::format("expected a table, got {}", TomlTypeName(item)));
    }
    CompareVariant variant;
    if (Status s = parser.Variant(*table, index, result.base, result.mode,
                                  names, variant);
        !s.ok()) {
      return s;
    }
    result.variants.push_back(std::move(variant));
  }

  const auto found = std::find_if(
      result.variants.begin(), result.variants.end(),
      [&](const CompareVariant& v) { return v.name == *baseline; });
  if (found == result.variants.end()) {
    std::string list;
    for (const CompareVariant& v : result.variants) {
      list += (list.empty() ? "" : ", ") + v.name;
    }
    return parser.Fail(*compare->get("baseline"), "compare.baseline",
                       fmt::format("no variant named {} (variants: {})",
                                   Quoted(*baseline), list));
  }
  result.baseline_index = static_cast<int>(found - result.variants.begin());
  plan = std::move(result);
  return Status::Ok();
}

}  // namespace avoidlab
