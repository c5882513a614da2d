#include "sim/output_directory.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace avoidlab {

std::string ManifestStatus(const std::filesystem::path& dir,
                           std::string* command) {
  std::ifstream in(dir / "manifest.json", std::ios::binary);
  if (!in) return "";
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json m = nlohmann::json::parse(text.str(), nullptr, false);
  if (!m.is_object() || m.value("tool", "") != "avoidlab") return "";
  if (command) {
    *command = "";
    const auto it = m.find("invocation");
    if (it != m.end() && it->is_array() && it->size() > 1 &&
        (*it)[1].is_string()) {
      *command = (*it)[1].get<std::string>();
    }
  }
  const auto status = m.find("status");
  return status != m.end() && status->is_string()
             ? status->get<std::string>()
             : std::string("complete");
}

void RemoveEntries(const std::filesystem::path& dir,
                   const std::vector<std::string>& entries) {
  std::error_code ec;
  for (const std::string& name : entries) {
    std::filesystem::remove_all(dir / name, ec);
    std::filesystem::remove_all(dir / (name + ".tmp"), ec);
  }
}

Status PrepareOutputDirectory(const std::filesystem::path& dir,
                              const OutputDirectoryPolicy& policy) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return Status::Ok();
  if (!fs::is_directory(dir, ec)) {
    return Status::Error(
        fmt::format("--out {}: exists and is not a directory", dir.string()));
  }
  if (fs::is_empty(dir, ec)) return Status::Ok();
  std::string command;
  const std::string status = ManifestStatus(dir, &command);
  const bool same_command = !status.empty() && command == policy.command;
  if (!policy.force) {
    if (same_command && (status == "running" || status == "interrupted")) {
      return Status::Error(fmt::format(
          "--out {}: holds an unfinished `avoidlab {}` study (status {}); "
          "continue it with --resume {}, or pass --force to start over",
          dir.string(), policy.command, status, dir.string()));
    }
    if (!same_command) {
      return Status::Error(fmt::format(
          "--out {}: is not empty and is not an output of `avoidlab {}`; "
          "choose another directory, or pass --force to write there (the "
          "files `avoidlab {}` writes are replaced, others are kept)",
          dir.string(), policy.command, policy.command));
    }
  }
  for (const std::string& name : policy.owned) {
    const fs::path entry = dir / name;
    for (const fs::path& p : {entry, fs::path(entry.string() + ".tmp")}) {
      fs::remove_all(p, ec);
      if (ec) {
        return Status::Error(fmt::format("--out {}: cannot remove {}: {}",
                                         dir.string(), p.string(),
                                         ec.message()));
      }
    }
  }
  return Status::Ok();
}

}  // namespace avoidlab
