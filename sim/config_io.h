#pragma once

// TOML <-> Config. Keys map 1:1 onto the Options fields described by
// Config::DescribeFields; unknown keys, wrong types, NaN and out-of-range
// values are errors naming the key path and the allowed range.

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "sim/config.h"

namespace avoidlab {

// Applies a TOML document (file contents) on top of `config`. `source` names
// it in messages. On error `config` is left unchanged.
Status ApplyTomlText(std::string_view text, std::string_view source,
                     Config& config);
Status ApplyTomlFile(const std::string& path, Config& config);
// Applies one `key.path=value` override; the value is TOML ("0.5", "true",
// "\"ngg\"") or a bare word taken as a string (ngg).
Status ApplySetting(std::string_view assignment, Config& config);

// The resolved config as TOML that reads back to the same Config.
std::string DumpConfigToml(const Config& config);
// The resolved config as a JSON object (for manifest.json).
nlohmann::json ConfigToJson(const Config& config);

struct ConfigKey {
  std::string key;  // "estimator.q_range"
  // real, integer, boolean, choice, text, text list, bounds table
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
// Every key of the config with its current value as the default.
std::vector<ConfigKey> ListConfigKeys(const Config& config);
// The reference table (Markdown) of every key.
std::string ConfigKeysMarkdown(const Config& config);

}  // namespace avoidlab
