#pragma once

// TOML text that the config's reader (config_reader.cc) and writer
// (config_writer.cc) share: key paths, strings and reals that read back to
// the same value, and the scalars of a settings table. Private to config/.

#include <toml++/toml.h>

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// "estimator" + "q_range" -> "estimator.q_range".
std::string JoinKey(const std::vector<std::string>& path,
                    std::string_view name);
// "dgg | ngg".
std::string JoinChoices(std::span<const std::string_view> choices);
// A basic TOML string: quotes, backslashes and control characters escaped.
std::string TomlString(std::string_view s);
// FormatReal, except that a negative zero is "-0.0".
std::string TomlReal(double value);
// The TOML text of a scalar node; nullopt for arrays, tables, dates.
std::optional<std::string> TomlScalarText(const toml::node& node);
std::string TomlStringList(const std::vector<std::string>& items);
std::string TomlIntegerList(const std::vector<long long>& items);
std::string TomlRealList(const std::vector<double>& items);
std::string TomlBounds(const BoundsOverrides& bounds);
// The one scalar TOML text stands for, as the table { v = <it> }; nullopt
// when it is not exactly one scalar.
std::optional<toml::table> ParseScalarText(std::string_view text);
// { "guidance.law" = "ngg", ... }: the keys quoted, each value as stored.
std::string TomlSettings(const Settings& settings);

}  // namespace avoidlab
