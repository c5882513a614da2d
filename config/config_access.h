#pragma once

// Typed access to one numeric field of a Config by its key path
// ("estimator.q_range"), validated like `--set` (same range, same message)
// but without formatting to TOML text and parsing it back. The tuning layer
// sets candidate parameters through this.

#include <string_view>

#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"

namespace avoidlab {

// The value of a real or integer field. Errors: unknown key, or a field that
// is not a number.
Status GetNumber(const Config& config, std::string_view key, double& value);

// Sets a real field, or an integer field to a whole number, after checking
// the field's allowed range. On error `config` is unchanged.
Status SetNumber(Config& config, std::string_view key, double value);

}  // namespace avoidlab
