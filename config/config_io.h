#pragma once

// TOML <-> Config. Keys map 1:1 onto the Options fields described by
// Config::DescribeFields; unknown keys, wrong types, NaN and out-of-range
// values are errors naming the key path and the allowed range.

#include <cstddef>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"

namespace avoidlab {

// Limits on what reaches the TOML parser. A config file is a regular file
// of at most kMaxConfigFileBytes (4 MiB; the largest shipped config is a
// few KiB), so no line or value can be larger either. A dotted key or table
// header has at most kMaxTomlKeyParts parts, and arrays and inline tables
// nest at most kMaxTomlNesting deep (the config's own keys, a bounds record
// included, need fewer than 10 parts and 2 levels). toml++ has no limit on
// the parts of a dotted key (one of 50 000 parts overflows the stack) and
// stops nested values only at 256 (TOML_MAX_NESTED_VALUES, fixed in
// Debian's compiled libtomlplusplus3 3.3).
inline constexpr std::size_t kMaxConfigFileBytes = std::size_t{4} << 20;
inline constexpr int kMaxTomlKeyParts = 32;
inline constexpr int kMaxTomlNesting = 32;

// Applies a TOML document (file contents) on top of `config`. `source` names
// it in messages. On error `config` is left unchanged.
Status ApplyTomlText(std::string_view text, std::string_view source,
                     Config& config);
// ReadConfigFile, then ApplyTomlText.
Status ApplyTomlFile(const std::string& path, Config& config);
// Applies one `key.path=value` override; the value is TOML ("0.5", "true",
// "\"ngg\"") or a bare word taken as a string (ngg). The key has at most
// kMaxTomlKeyParts parts and the value obeys CheckTomlLimits.
Status ApplySetting(std::string_view assignment, Config& config);

// The contents of a config file, which must be a regular file (checked
// before it is opened, and again on the open file) of at most
// kMaxConfigFileBytes; at most one byte more is ever read. Errors:
// "PATH: not a regular file (a directory)", "PATH: cannot open config file
// (No such file or directory)", "PATH: 5000000 bytes; a config file may
// have at most 4194304 bytes (4 MiB)".
Status ReadConfigFile(const std::string& path, std::string& text);
// Scans TOML text outside strings and comments, without parsing it, for a
// dotted key or table header of more than kMaxTomlKeyParts parts and for
// arrays and inline tables nested deeper than kMaxTomlNesting: "SOURCE:LINE:
// a dotted key or table header with more than 32 parts (the limit is 32)".
// ApplyTomlText calls it before the parser sees the text.
Status CheckTomlLimits(std::string_view text, std::string_view source);
// ReadConfigFile and CheckTomlLimits, for a file another reader parses.
Status CheckConfigFile(const std::string& path);

// The resolved config as TOML that reads back to the same Config: every
// real reads back bit-identical (a negative zero is written -0.0); a list
// of tables is written as [[name]] tables (an empty one as name = []).
std::string DumpConfigToml(const Config& config);
// The resolved config as a JSON object (for manifest.json).
nlohmann::json ConfigToJson(const Config& config);

struct ConfigKey {
  std::string key;  // "estimator.q_range"
  // real, integer, boolean, choice, text, text list, integer list, real
  // list, bounds table, settings table, table list
  std::string type;
  std::string default_value;  // the current value as TOML text
  std::string allowed;        // "[0, inf)", "dgg | ngg"
  std::string unit;
  std::string doc;
  RealRange range{};  // allowed values of a real or integer field
  std::optional<Tunable> tunable{};  // declared search bounds and scale
  bool applies = true;      // every condition on the tunable holds here
  std::string condition{};  // "a track uses spherical_ekf", "" = always
};
// Every key of the config with its current value as the default. A list
// of tables is one key (its value an array of inline tables), then the keys
// of its elements once, as "compare.variant[].name", with the values of a
// default element.
std::vector<ConfigKey> ListConfigKeys(const Config& config);
// The reference table (Markdown) of every key.
std::string ConfigKeysMarkdown(const Config& config);

}  // namespace avoidlab
