#pragma once

// Output files (DESIGN Outputs): atomic writes (temp file + rename), the
// manifest with build and host information, UTC timestamps.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>

#include "common/status.h"

namespace avoidlab {

// Writes `content` to `path` through `path.tmp` and a rename, so a reader
// never sees a half-written file.
Status WriteFileAtomic(const std::filesystem::path& path,
                       std::string_view content);

// Creates `dir` (and parents) if needed.
Status EnsureDirectory(const std::filesystem::path& dir);

std::string UtcTimestamp(std::chrono::system_clock::time_point t);

// version, git hash, build type, compiler, host name, hardware threads.
nlohmann::json BuildAndHostInfo();

// Appends completed runs to `runs.partial.csv` as they finish (flushed per
// run), so an interrupted study keeps them; removed once runs.csv is final.
class PartialRunsFile {
 public:
  PartialRunsFile() = default;
  Status Open(const std::filesystem::path& path, const std::string& header);
  void Append(const std::string& row);
  void Remove();

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace avoidlab
