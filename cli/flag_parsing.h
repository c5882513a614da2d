#pragma once

// Strict parsing of command-line flag values. Every message starts with the
// flag and the text exactly as given, in single quotes, e.g.
// "--runs '0x10': not a decimal integer ...", so a value is never reported
// as a number it was silently converted or clamped to.

#include <string>
#include <string_view>

#include "avoidlab/common/status.h"

namespace avoidlab {

// The flag's text in single quotes, as given (a text longer than 120 bytes
// is cut, and its length given).
std::string QuoteFlagText(std::string_view text);

// A decimal integer in [lo, hi]: an optional '-' and the digits 0-9, with
// no leading zero (except "0" itself) and nothing else: no '+', white space,
// "0x", exponent, fraction or digit separator. `key` names the config key
// the flag sets ("" for none) in the message:
//   --runs '': empty value; expected a decimal integer in [1, 100000000]
//   (monte_carlo.runs)
//   --runs '1e3': not a decimal integer (digits 0-9, optionally after '-',
//   no leading zeros); expected a decimal integer in [1, 100000000] ...
//   --runs '0': monte_carlo.runs: value 0 is out of range; allowed range
//   [1, 100000000]
// A value outside the range of long long is out of range in the same words.
Status ParseIntegerFlag(std::string_view flag, std::string_view text,
                        long long lo, long long hi, std::string_view key,
                        long long& value);

// An empty text is an error: "--out '': empty value; expected a
// directory". `expected` says what the flag takes.
Status RequireNonEmptyFlag(std::string_view flag, std::string_view text,
                           std::string_view expected);

}  // namespace avoidlab
