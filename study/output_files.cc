#include "avoidlab/study/output_files.h"

#include "avoidlab/study/atomic_files.h"

namespace avoidlab {

void OutputFiles::Put(const std::string& name, std::string content) {
  files_[name] = std::move(content);
}

void OutputFiles::Append(const std::string& name, std::string_view content) {
  files_[name].append(content);
}

void OutputFiles::Remove(const std::string& name) { files_.erase(name); }

void OutputFiles::RemoveTree(const std::string& name) {
  files_.erase(name);
  const std::string folder = name + "/";
  for (auto it = files_.lower_bound(folder);
       it != files_.end() && it->first.starts_with(folder);) {
    it = files_.erase(it);
  }
}

bool OutputFiles::Has(const std::string& name) const {
  return files_.contains(name);
}

Status OutputFiles::Write(const std::filesystem::path& dir) const {
  for (const auto& [name, content] : files_) {
    const std::filesystem::path path = dir / name;
    if (Status s = EnsureDirectory(path.parent_path()); !s.ok()) return s;
    if (Status s = WriteFileAtomic(path, content); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace avoidlab
