#include "avoidlab/cli/output_flags.h"

#include <fmt/format.h>

#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/stop_signal.h"

namespace avoidlab {

Status PrepareOut(const SharedFlags& flags, const StudyDirectory& dir) {
  return dir.Prepare(flags.force);
}

Status StartSingleRunOutput(const SharedFlags& flags, const Config& config,
                            OutputKind kind, StudyDirectory& dir) {
  if (Status s = PreflightMemory(config, {1, 1, /*with_trace=*/true});
      !s.ok()) {
    return s;
  }
  dir = StudyDirectory(OutputDirectory(flags, std::string(OutputCommand(kind))),
                       kind);
  if (Status s = PrepareOut(flags, dir); !s.ok()) return s;
  InstallStopHandlers(CommandLabel(OutputCommand(kind)));
  return Status::Ok();
}

Status CheckResumeDirectory(const SharedFlags& flags,
                            const StudyDirectory& dir) {
  if (flags.force) {
    return Status::Error("--force and --resume exclude each other");
  }
  std::error_code ec;
  if (!flags.out.empty() &&
      !std::filesystem::equivalent(flags.out, dir.path(), ec)) {
    return Status::Error(
        fmt::format("--resume {} writes into that directory; drop --out {}",
                    dir.path().string(), flags.out));
  }
  return dir.CheckResumable();
}

}  // namespace avoidlab
