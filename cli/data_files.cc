#include "avoidlab/cli/data_files.h"

#include <cstdlib>
#include <system_error>
#include <vector>

#include "avoidlab/cli/command_line.h"

namespace avoidlab {
namespace {

std::string& Fallback() {
  static std::string directory;
  return directory;
}

std::string& PackageDirectory() {
  static std::string directory;
  return directory;
}

std::vector<std::filesystem::path> DataDirectories() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("AVOIDLAB_DATA_DIR"); env && *env) {
    dirs.emplace_back(env);
  }
  std::error_code error;
  const std::filesystem::path self =
      std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    dirs.push_back(self.parent_path().parent_path() / "share" / "avoidlab");
  }
  if (!Fallback().empty()) dirs.emplace_back(Fallback());
  if (!PackageDirectory().empty()) dirs.emplace_back(PackageDirectory());
  return dirs;
}

}  // namespace

void SetDataDirectoryFallback(std::string directory) {
  Fallback() = std::move(directory);
}

void SetPackageDataDirectory(std::string directory) {
  PackageDirectory() = std::move(directory);
}

std::optional<std::filesystem::path> FindPlotScript(const std::string& name,
                                                    std::string* searched) {
  for (const std::filesystem::path& dir : DataDirectories()) {
    const std::filesystem::path path = dir / "plots" / name;
    std::error_code error;
    if (std::filesystem::is_regular_file(path, error)) return path;
    if (searched) {
      if (!searched->empty()) *searched += ", ";
      *searched += (dir / "plots").string();
    }
  }
  return std::nullopt;
}

}  // namespace avoidlab
