#include "apps/output_flags.h"

#include <fmt/format.h>

namespace avoidlab {

Status PrepareOut(const SharedFlags& flags, const StudyDirectory& dir) {
  return dir.Prepare(flags.force);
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
