#include "apps/output_flags.h"

#include <fmt/format.h>

#include "sim/output_directory.h"

namespace avoidlab {

Status PrepareOut(const SharedFlags& flags, const std::filesystem::path& out,
                  const std::string& command,
                  const std::vector<std::string>& owned) {
  return PrepareOutputDirectory(out, {command, owned, flags.force});
}

Status CheckResumeDirectory(const SharedFlags& flags,
                            const std::filesystem::path& dir,
                            const std::string& command) {
  if (flags.force) {
    return Status::Error("--force and --resume exclude each other");
  }
  std::error_code ec;
  if (!flags.out.empty() &&
      !std::filesystem::equivalent(flags.out, dir, ec)) {
    return Status::Error(fmt::format(
        "--resume {} writes into that directory; drop --out {}", dir.string(),
        flags.out));
  }
  if (!std::filesystem::is_directory(dir, ec)) {
    return Status::Error(
        fmt::format("--resume {}: no such directory", dir.string()));
  }
  std::string found;
  const std::string status = ManifestStatus(dir, &found);
  if (status.empty() || found != command) {
    return Status::Error(fmt::format(
        "--resume {}: holds no `avoidlab {}` output (no manifest.json of "
        "that command)",
        dir.string(), command));
  }
  return Status::Ok();
}

}  // namespace avoidlab
