#pragma once

// --out, --force and --resume of the commands that write a directory: the
// policy of the study directory (study/study_directory.h) applied to the
// flags.

#include <filesystem>

#include "avoidlab/cli/shared_flags.h"
#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"
#include "avoidlab/study/study_directory.h"

namespace avoidlab {

// Refuses or clears `dir` before any work (StudyDirectory::Prepare with
// --force).
Status PrepareOut(const SharedFlags& flags, const StudyDirectory& dir);

// The start of a command that writes one run's files (run, replay): the
// memory preflight with the per-step trace, then --out (default
// results/<command>) under the policy, then the stop handlers. Errors are
// bad input.
Status StartSingleRunOutput(const SharedFlags& flags, const Config& config,
                            OutputKind kind, StudyDirectory& dir);

// --resume DIR: DIR holds an output of the command (any status), and --out,
// if given, names the same directory; --force is not given.
Status CheckResumeDirectory(const SharedFlags& flags,
                            const StudyDirectory& dir);

}  // namespace avoidlab
