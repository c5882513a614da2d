#include "avoidlab/config/toml_text.h"

#include <fmt/format.h>

#include <cmath>

namespace avoidlab {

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

// A basic TOML string: quotes, backslashes and control characters escaped
// (a value may hold a newline, which a basic string may not).
std::string TomlString(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      out += fmt::format("\\u{:04X}", u);
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// FormatReal, except that a negative zero is "-0.0": TOML reads "-0" as
// the integer 0, which would lose the sign. Every other text FormatReal
// gives reads back as the same double: the shortest round-trip digits, or
// an integer below 1e16, which converts exactly.
std::string TomlReal(double value) {
  if (value == 0.0 && std::signbit(value)) return "-0.0";
  return FormatReal(value);
}

// The TOML text of a scalar (a setting's value); nullopt for arrays,
// tables, dates and times. A float stays a float ("20.0", not "20").
std::optional<std::string> TomlScalarText(const toml::node& node) {
  if (auto s = node.as_string()) return TomlString(s->get());
  if (auto i = node.as_integer()) return std::to_string(i->get());
  if (auto b = node.as_boolean()) return b->get() ? "true" : "false";
  if (auto f = node.as_floating_point()) {
    std::string text = TomlReal(f->get());
    if (text.find_first_not_of("+-0123456789") == std::string::npos) {
      text += ".0";
    }
    return text;
  }
  return std::nullopt;
}

std::string TomlStringList(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i ? ", " : "") + TomlString(items[i]);
  }
  return out + "]";
}

std::string TomlIntegerList(const std::vector<long long>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i ? ", " : "") + std::to_string(items[i]);
  }
  return out + "]";
}

std::string TomlRealList(const std::vector<double>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i ? ", " : "") + TomlReal(items[i]);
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
    if (b.lo) add("lo = " + TomlReal(*b.lo));
    if (b.hi) add("hi = " + TomlReal(*b.hi));
    if (b.scale) {
      add("scale = " +
          TomlString(kSearchScaleNames[static_cast<int>(*b.scale)]));
    }
    out += fmt::format("{} {} = {{{} }}", first_key ? "" : ",", key, inner);
    first_key = false;
  }
  return out + (bounds.empty() ? "}" : " }");
}

// The one scalar that TOML text stands for ("\"ngg\"", "0.5", "true"), as
// the table { v = <it> }; nullopt when it is not exactly one scalar (a bare
// word, an array). One line that opens no array or table, so the parser
// cannot nest.
std::optional<toml::table> ParseScalarText(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (text.find_first_of("\r\n") != std::string_view::npos ||
      first == std::string_view::npos || text[first] == '[' ||
      text[first] == '{') {
    return std::nullopt;
  }
  try {
    toml::table table = toml::parse("v = " + std::string(text));
    const toml::node* v = table.get("v");
    if (table.size() != 1 || !v || !TomlScalarText(*v)) return std::nullopt;
    return table;
  } catch (const toml::parse_error&) {
    return std::nullopt;
  }
}

// { "guidance.law" = "ngg", "estimator.q_range" = 0.5 }: the keys quoted,
// each value as stored; a value that is not TOML scalar text is written as
// a string, which ApplySetting reads the same way as the bare word.
std::string TomlSettings(const Settings& settings) {
  std::string out = "{";
  for (std::size_t i = 0; i < settings.size(); ++i) {
    const Setting& s = settings[i];
    const std::string value =
        ParseScalarText(s.value) ? s.value : TomlString(s.value);
    out += fmt::format("{} {} = {}", i ? "," : "", TomlString(s.key), value);
  }
  return out + (settings.empty() ? "}" : " }");
}

}  // namespace avoidlab
