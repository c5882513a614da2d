#pragma once

// The files of one command's output held in memory instead of a directory
// (the Python package): each path below the output directory ("runs.csv",
// "variants/x/runs.csv") with its bytes, exactly what the command writes
// there. A StudyDirectory or a tuning journal over OutputFiles writes here;
// Write puts them into a directory byte for byte.

#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "avoidlab/common/status.h"

namespace avoidlab {

class OutputFiles {
 public:
  // Creates or replaces the file `name`.
  void Put(const std::string& name, std::string content);
  // Appends to the file `name` (created empty first).
  void Append(const std::string& name, std::string_view content);
  void Remove(const std::string& name);
  // Removes `name` and every file below the folder `name`.
  void RemoveTree(const std::string& name);

  bool Has(const std::string& name) const;
  // By path, in byte order of the names.
  const std::map<std::string, std::string>& files() const { return files_; }

  // Every file into `dir` (created), each written atomically.
  Status Write(const std::filesystem::path& dir) const;

 private:
  std::map<std::string, std::string> files_;
};

}  // namespace avoidlab
