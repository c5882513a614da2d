#pragma once

// The --out policy (docs/cli.md, The --out policy), checked before any work:
// - a missing or empty directory is used as it is;
// - a finished output of the same command (its manifest.json says so) is
//   replaced: the entries the command owns are removed first, any other
//   file is kept;
// - an unfinished study of the same command (manifest status running or
//   interrupted) is refused, since --resume DIR continues it; --force
//   starts over;
// - any other non-empty directory is refused; --force writes there anyway,
//   removing only the entries the command owns.
// So no old file of a command's output set survives next to new ones.

#include <filesystem>
#include <string>
#include <vector>

#include "common/status.h"

namespace avoidlab {

struct OutputDirectoryPolicy {
  std::string command;              // "mc", "run", "reproduce", ...
  std::vector<std::string> owned;   // entries (files or folders) it writes
  bool force = false;
};

// Refusals are bad input (exit 2); a failed removal is a failure, reported
// the same way.
Status PrepareOutputDirectory(const std::filesystem::path& dir,
                              const OutputDirectoryPolicy& policy);

// Removes the given entries of `dir` (and their .tmp), best effort: what a
// command whose writing failed half-way leaves behind.
void RemoveEntries(const std::filesystem::path& dir,
                   const std::vector<std::string>& entries);

// The status recorded in DIR/manifest.json ("running", "interrupted",
// "complete", "failed"; "complete" for a manifest without one), or empty
// when DIR has no avoidlab manifest. `command` receives its command.
std::string ManifestStatus(const std::filesystem::path& dir,
                           std::string* command = nullptr);

}  // namespace avoidlab
