#pragma once

// Atomic output files: a file written through a temporary and a rename, a
// set of files renamed together, and the streamed partial runs file.

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"

namespace avoidlab {

// Writes `content` to `path` through `path.tmp` and a rename, so a reader
// never sees a half-written file. On a failed write (a full disk) the
// temporary is removed and `path` is left as it was.
Status WriteFileAtomic(const std::filesystem::path& path,
                       std::string_view content);

// A set of files that must appear together or not at all (runs.csv,
// summary.json, manifest.json of a study): Stage writes each as NAME.tmp;
// Commit renames them in order (the manifest last), so a reader never sees
// a complete-looking set that is not. Whatever is not committed is removed
// when the set goes out of scope.
class StagedFiles {
 public:
  StagedFiles() = default;
  StagedFiles(const StagedFiles&) = delete;
  StagedFiles& operator=(const StagedFiles&) = delete;
  ~StagedFiles();
  Status Stage(const std::filesystem::path& path, std::string_view content);
  Status Commit();

 private:
  std::vector<std::filesystem::path> staged_;  // final names, in order
};

// Tests: the k-th write from now on (1 = the next; counting every
// WriteFileAtomic, StagedFiles::Stage and PartialRunsFile write) fails as
// if the disk were full; 0 turns the fault off.
void SetWriteFaultForTesting(long long k);

// Creates `dir` (and parents) if needed.
Status EnsureDirectory(const std::filesystem::path& dir);

// Appends completed runs to `runs.partial.csv` as they finish (one write
// per row, straight to the file), so an interrupted or killed study keeps
// every whole row; removed once runs.csv is final. A failed write is cut
// back to the last whole row and reported, so the file never ends
// mid-row.
class PartialRunsFile {
 public:
  PartialRunsFile() = default;
  PartialRunsFile(const PartialRunsFile&) = delete;
  PartialRunsFile& operator=(const PartialRunsFile&) = delete;
  ~PartialRunsFile();
  // Creates the file with `header`.
  Status Open(const std::filesystem::path& path, const std::string& header);
  // Continues an existing file whose first `keep_bytes` hold the header
  // and whole rows (a torn last row beyond them is cut off).
  Status OpenForAppend(const std::filesystem::path& path, long long keep_bytes);
  Status Append(std::string_view row);
  void Close();
  void Remove();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  long long size_ = 0;  // bytes of whole rows written
};

}  // namespace avoidlab
