#pragma once

// --out, --force and --resume of the commands that write a directory
// (run, mc, reproduce, compare): the policy of sim/output_directory.h
// applied to the flags.

#include <filesystem>
#include <string>
#include <vector>

#include "apps/shared_flags.h"
#include "common/status.h"

namespace avoidlab {

// Refuses or clears `out` before any work (`owned`: the entries the
// command writes there).
Status PrepareOut(const SharedFlags& flags, const std::filesystem::path& out,
                  const std::string& command,
                  const std::vector<std::string>& owned);

// --resume DIR: DIR holds an output of `command` (any status), and --out,
// if given, names the same directory.
Status CheckResumeDirectory(const SharedFlags& flags,
                            const std::filesystem::path& dir,
                            const std::string& command);

}  // namespace avoidlab
