#pragma once

// "a table", "an integer", ...: how config errors name a TOML value's type.
// For the files that parse TOML themselves (toml++ is linked privately).

#include <toml++/toml.h>

#include <string_view>

namespace avoidlab {

inline std::string_view TomlTypeName(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    default:
      return "a date/time";
  }
}

}  // namespace avoidlab
