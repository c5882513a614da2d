#pragma once

// The whole of a file as bytes, or an error naming it.

#include <filesystem>
#include <string>

#include "avoidlab/common/status.h"

namespace avoidlab {

Status ReadWholeFile(const std::filesystem::path& path, std::string& text);

}  // namespace avoidlab
