#include "avoidlab/study/atomic_files.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace avoidlab {

namespace {

std::atomic<long long> g_writes_until_fault{0};

// True when the write-fault seam says this write fails.
bool InjectedWriteFault() {
  if (g_writes_until_fault.load() <= 0) return false;
  return g_writes_until_fault.fetch_sub(1) == 1;
}

Status WriteTemporary(const std::filesystem::path& tmp,
                      std::string_view content) {
  bool ok = !InjectedWriteFault();
  if (ok) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      return Status::Error(fmt::format("cannot write {}: {}", tmp.string(),
                                       std::strerror(errno)));
    }
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    out.close();
    ok = static_cast<bool>(out);
  }
  if (!ok) {
    const int error = errno;
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    return Status::Error(fmt::format(
        "write failed: {}: {}", tmp.string(),
        error != 0 ? std::strerror(error) : "the write did not complete"));
  }
  return Status::Ok();
}

std::filesystem::path TemporaryOf(const std::filesystem::path& path) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  return tmp;
}

}  // namespace

void SetWriteFaultForTesting(long long k) { g_writes_until_fault.store(k); }

Status WriteFileAtomic(const std::filesystem::path& path,
                       std::string_view content) {
  const std::filesystem::path tmp = TemporaryOf(path);
  errno = 0;
  if (Status s = WriteTemporary(tmp, content); !s.ok()) return s;
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    return Status::Error(fmt::format("cannot rename {} to {}: {}", tmp.string(),
                                     path.string(), ec.message()));
  }
  return Status::Ok();
}

StagedFiles::~StagedFiles() {
  std::error_code ec;
  for (const std::filesystem::path& path : staged_) {
    std::filesystem::remove(TemporaryOf(path), ec);
  }
}

Status StagedFiles::Stage(const std::filesystem::path& path,
                          std::string_view content) {
  errno = 0;
  if (Status s = WriteTemporary(TemporaryOf(path), content); !s.ok()) {
    return s;
  }
  staged_.push_back(path);
  return Status::Ok();
}

Status StagedFiles::Commit() {
  std::error_code ec;
  for (std::size_t i = 0; i < staged_.size(); ++i) {
    std::filesystem::rename(TemporaryOf(staged_[i]), staged_[i], ec);
    if (ec) {
      // Undo the renames done so far: no part of the set stays.
      for (std::size_t j = 0; j < i; ++j) {
        std::error_code ignored;
        std::filesystem::remove(staged_[j], ignored);
      }
      return Status::Error(fmt::format("cannot rename {}.tmp: {}",
                                       staged_[i].string(), ec.message()));
    }
  }
  staged_.clear();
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

PartialRunsFile::~PartialRunsFile() { Close(); }

Status PartialRunsFile::Open(const std::filesystem::path& path,
                             const std::string& header) {
  Close();
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    return Status::Error(fmt::format("cannot write {}: {}", path.string(),
                                     std::strerror(errno)));
  }
  size_ = 0;
  return Append(header);
}

Status PartialRunsFile::OpenForAppend(const std::filesystem::path& path,
                                      long long keep_bytes) {
  Close();
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0 || ::ftruncate(fd_, keep_bytes) != 0 ||
      ::lseek(fd_, keep_bytes, SEEK_SET) != keep_bytes) {
    return Status::Error(fmt::format("cannot continue {}: {}", path.string(),
                                     std::strerror(errno)));
  }
  size_ = keep_bytes;
  return Status::Ok();
}

Status PartialRunsFile::Append(std::string_view row) {
  if (fd_ < 0) return Status::Ok();
  std::size_t written = 0;
  int error = 0;
  if (InjectedWriteFault()) {
    error = ENOSPC;
    // A short write, as a full disk gives: half the row reaches the file.
    [[maybe_unused]] const auto n = ::write(fd_, row.data(), row.size() / 2);
  } else {
    while (written < row.size()) {
      const ssize_t n =
          ::write(fd_, row.data() + written, row.size() - written);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        error = n < 0 ? errno : ENOSPC;
        break;
      }
      written += static_cast<std::size_t>(n);
    }
  }
  if (error == 0) {
    size_ += static_cast<long long>(row.size());
    return Status::Ok();
  }
  // Cut a torn row off so the file keeps whole rows only.
  [[maybe_unused]] const int cut = ::ftruncate(fd_, size_);
  Close();
  return Status::Error(fmt::format("write failed: {}: {}", path_.string(),
                                   std::strerror(error)));
}

void PartialRunsFile::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void PartialRunsFile::Remove() {
  Close();
  if (path_.empty()) return;
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

}  // namespace avoidlab
