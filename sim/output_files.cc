#include "sim/output_files.h"

#include <fmt/chrono.h>
#include <fmt/format.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <thread>

#ifndef AVOIDLAB_GIT_HASH
#define AVOIDLAB_GIT_HASH "unknown"
#endif
#ifndef AVOIDLAB_BUILD_TYPE
#define AVOIDLAB_BUILD_TYPE "unknown"
#endif
#ifndef AVOIDLAB_VERSION
#define AVOIDLAB_VERSION "0.0.0"
#endif

namespace avoidlab {

Status WriteFileAtomic(const std::filesystem::path& path,
                       std::string_view content) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return Status::Error(fmt::format("cannot write {}", tmp.string()));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      return Status::Error(fmt::format("write failed: {}", tmp.string()));
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    return Status::Error(fmt::format("cannot rename {} to {}: {}", tmp.string(),
                                     path.string(), ec.message()));
  }
  return Status::Ok();
}

Status EnsureDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    return Status::Error(fmt::format("cannot create output directory {}: {}",
                                     dir.string(), ec.message()));
  }
  return Status::Ok();
}

std::string UtcTimestamp(std::chrono::system_clock::time_point t) {
  const auto seconds = std::chrono::floor<std::chrono::seconds>(t);
  return fmt::format("{:%Y-%m-%dT%H:%M:%SZ}", seconds);
}

nlohmann::json BuildAndHostInfo() {
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
  return {{"version", AVOIDLAB_VERSION},
          {"git", AVOIDLAB_GIT_HASH},
          {"build_type", AVOIDLAB_BUILD_TYPE},
          {"compiler", __VERSION__},
          {"host", host},
          {"hardware_threads", std::thread::hardware_concurrency()}};
}

Status PartialRunsFile::Open(const std::filesystem::path& path,
                             const std::string& header) {
  path_ = path;
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_)
    return Status::Error(fmt::format("cannot write {}", path.string()));
  out_ << header;
  out_.flush();
  return Status::Ok();
}

void PartialRunsFile::Append(const std::string& row) {
  if (!out_.is_open()) return;
  out_ << row;
  out_.flush();
}

void PartialRunsFile::Remove() {
  if (!out_.is_open()) return;
  out_.close();
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace avoidlab
