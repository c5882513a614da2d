#include "avoidlab/study/study_directory.h"

#include <fmt/format.h>

#include "avoidlab/common/read_file.h"
#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/study/paper_studies.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

// The first key (dotted path) whose value differs between two config JSON
// objects; empty when they agree. monte_carlo.threads may differ: results
// do not depend on it.
std::string FirstDifference(const nlohmann::json& a, const nlohmann::json& b,
                            const std::string& prefix, std::string& was,
                            std::string& now) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : b.items()) {
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (path == "monte_carlo.threads") continue;
      if (!a.contains(key)) {
        was = "absent";
        now = value.dump();
        return path;
      }
      const std::string d = FirstDifference(a[key], value, path, was, now);
      if (!d.empty()) return d;
    }
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) {
        was = value.dump();
        now = "absent";
        return prefix.empty() ? key : prefix + "." + key;
      }
    }
    return "";
  }
  if (a == b) return "";
  was = a.dump();
  now = b.dump();
  return prefix;
}

}  // namespace

std::string_view OutputCommand(OutputKind kind) {
  constexpr std::string_view kNames[] = {"run",  "mc",      "reproduce",
                                         "tune", "compare", "replay"};
  return kNames[static_cast<int>(kind)];
}

std::vector<std::string> OutputEntries(OutputKind kind) {
  switch (kind) {
    case OutputKind::kRun:
      return {"trace.csv", "runs.csv", "summary.json", "manifest.json",
              "plots"};
    case OutputKind::kMc:
      return {"manifest.json",    "runs.csv",
              "runs.partial.csv", "summary.json",
              "series_time.csv",  "series_tgo.csv",
              "timing.csv",       "plots"};
    case OutputKind::kReproduce: {
      std::vector<std::string> entries = {"tables.txt", "summary.json",
                                          "manifest.json"};
      for (const PaperStudy& study : kPaperStudies) {
        entries.emplace_back(study.id);
      }
      return entries;
    }
    case OutputKind::kTune:
      return {"journal.jsonl", "tuned.toml",    "report.md",
              "summary.json",  "manifest.json", "validation"};
    case OutputKind::kCompare:
      return {"report.md",      "summary.json", "manifest.json",
              "bands.csv",      "paired.csv",   "gap.csv",
              "estimation.csv", "daa.csv",      "series_time.csv",
              "series_tgo.csv", "variants",     "plots"};
    case OutputKind::kReplay:
      return {"trace.csv", "runs.csv", "manifest.json"};
  }
  return {};
}

StudyDirectory::StudyDirectory(fs::path dir, OutputKind kind)
    : dir_(std::move(dir)), kind_(kind) {}
StudyDirectory::StudyDirectory(OutputFiles* files, OutputKind kind,
                               std::string prefix)
    : memory_(files), prefix_(std::move(prefix)), kind_(kind) {}
StudyDirectory::StudyDirectory(StudyDirectory&&) noexcept = default;
StudyDirectory& StudyDirectory::operator=(StudyDirectory&&) noexcept = default;
StudyDirectory::~StudyDirectory() = default;

StudyDirectory StudyDirectory::Study(const std::string& name) const {
  if (memory_)
    return StudyDirectory(memory_, OutputKind::kMc, Entry(name) + "/");
  return writes() ? StudyDirectory(dir_ / name, OutputKind::kMc)
                  : StudyDirectory();
}

std::string StudyDirectory::Entry(const std::string& name) const {
  if (memory_) return prefix_ + name;
  return (dir_ / name).string();
}

Status StudyDirectory::Prepare(bool force) const {
  if (memory_) return Status::Ok();
  std::error_code ec;
  if (!fs::exists(dir_, ec)) return Status::Ok();
  if (!fs::is_directory(dir_, ec)) {
    return Status::Error(
        fmt::format("--out {}: exists and is not a directory", dir_.string()));
  }
  if (fs::is_empty(dir_, ec)) return Status::Ok();
  const std::string_view command = OutputCommand(kind_);
  std::string found;
  const std::string status = ManifestStatus(dir_, &found);
  const bool same_command = !status.empty() && found == command;
  if (!force) {
    if (same_command && (status == "running" || status == "interrupted")) {
      return Status::Error(fmt::format(
          "--out {}: holds an unfinished `avoidlab {}` study (status {}); "
          "continue it with --resume {}, or pass --force to start over",
          dir_.string(), command, status, dir_.string()));
    }
    if (!same_command) {
      return Status::Error(fmt::format(
          "--out {}: is not empty and is not an output of `avoidlab {}`; "
          "choose another directory, or pass --force to write there (the "
          "files `avoidlab {}` writes are replaced, others are kept)",
          dir_.string(), command, command));
    }
  }
  for (const std::string& name : OutputEntries(kind_)) {
    const fs::path entry = dir_ / name;
    for (const fs::path& p : {entry, fs::path(entry.string() + ".tmp")}) {
      fs::remove_all(p, ec);
      if (ec) {
        return Status::Error(fmt::format("--out {}: cannot remove {}: {}",
                                         dir_.string(), p.string(),
                                         ec.message()));
      }
    }
  }
  return Status::Ok();
}

Status StudyDirectory::CheckResumable() const {
  if (memory_) return Status::Error("--resume: not in memory");
  std::error_code ec;
  if (!fs::is_directory(dir_, ec)) {
    return Status::Error(
        fmt::format("--resume {}: no such directory", dir_.string()));
  }
  std::string found;
  const std::string status = ManifestStatus(dir_, &found);
  if (status.empty() || found != OutputCommand(kind_)) {
    return Status::Error(fmt::format(
        "--resume {}: holds no `avoidlab {}` output (no manifest.json of "
        "that command)",
        dir_.string(), OutputCommand(kind_)));
  }
  return Status::Ok();
}

Status StudyDirectory::LoadResume(const Config& config,
                                  const RunsCsvLayout& layout,
                                  ResumeState& state) const {
  state = ResumeState{};
  if (memory_) return Status::Ok();  // a study in memory starts afresh
  std::string text;
  if (!ReadWholeFile(dir_ / "manifest.json", text).ok()) {
    if (fs::exists(dir_ / "runs.partial.csv")) {
      return Status::Error(fmt::format(
          "--resume {}: runs.partial.csv has no manifest.json beside it, so "
          "its config cannot be checked",
          dir_.string()));
    }
    return Status::Ok();  // nothing was started there
  }
  const nlohmann::json manifest = nlohmann::json::parse(text, nullptr, false);
  if (!manifest.is_object() || !manifest.contains("config") ||
      !manifest.contains("build")) {
    return Status::Error(fmt::format(
        "--resume {}: manifest.json is not an avoidlab study manifest",
        dir_.string()));
  }
  const nlohmann::json build = BuildAndHostInfo();
  for (const char* key : {"version", "git", "build_type"}) {
    if (manifest["build"].value(key, "") != build.value(key, "")) {
      return Status::Error(fmt::format(
          "--resume {}: the study was run by another build: build.{} was {}, "
          "this binary has {}",
          dir_.string(), key, manifest["build"].value(key, ""),
          build.value(key, "")));
    }
  }
  std::string was, now;
  const std::string key =
      FirstDifference(manifest["config"], ConfigToJson(config), "", was, now);
  if (!key.empty()) {
    return Status::Error(fmt::format(
        "--resume {}: the study was run with another config: {} was {}, now "
        "{} (give the same --config, --overlay, --set and --runs/--seed)",
        dir_.string(), key, was, now));
  }
  state.complete = manifest.value("status", "complete") == "complete";
  const fs::path file =
      dir_ / (state.complete ? "runs.csv" : "runs.partial.csv");
  if (!ReadWholeFile(file, text).ok()) {
    if (state.complete) {
      return Status::Error(fmt::format(
          "--resume {}: the manifest says complete but runs.csv is missing",
          dir_.string()));
    }
    return Status::Ok();  // stopped before the first row
  }
  return ReadRunsCsv(text, file.string(), layout, config.monte_carlo.runs,
                     state.done);
}

Status StudyDirectory::WriteManifest(const Manifest& manifest,
                                     std::string_view status, int threads) {
  if (!writes()) return Status::Ok();
  if (memory_) {
    memory_->Put(Entry("manifest.json"), manifest.Text(status, threads));
    return Status::Ok();
  }
  if (Status s = EnsureDirectory(dir_); !s.ok()) return s;
  return WriteFileAtomic(dir_ / "manifest.json",
                         manifest.Text(status, threads));
}

Status StudyDirectory::OpenPartialRuns(const RunsCsvLayout& layout,
                                       long long keep_bytes) {
  if (!writes()) return Status::Ok();
  if (memory_) {
    memory_->Put(Entry("runs.partial.csv"), RunsCsvHeader(layout));
    return Status::Ok();
  }
  partial_ = std::make_unique<PartialRunsFile>();
  const fs::path path = dir_ / "runs.partial.csv";
  if (keep_bytes > 0 && fs::exists(path)) {
    return partial_->OpenForAppend(path, keep_bytes);
  }
  return partial_->Open(path, RunsCsvHeader(layout));
}

Status StudyDirectory::AppendPartialRow(std::string_view row) {
  if (memory_) {
    memory_->Append(Entry("runs.partial.csv"), row);
    return Status::Ok();
  }
  if (!partial_) return Status::Ok();
  return partial_->Append(row);
}

void StudyDirectory::ClosePartialRuns() {
  if (partial_) partial_->Close();
}

Status StudyDirectory::Stage(const std::string& name,
                             std::string_view content) {
  if (!writes()) return Status::Ok();
  if (memory_) {
    memory_staged_.emplace_back(Entry(name), std::string(content));
    return Status::Ok();
  }
  if (!staged_) staged_ = std::make_unique<StagedFiles>();
  const fs::path path = dir_ / name;
  if (Status s = EnsureDirectory(path.parent_path()); !s.ok()) return s;
  return staged_->Stage(path, content);
}

Status StudyDirectory::StageRuns(const std::string& name,
                                 const std::vector<EpisodeResult>& results,
                                 const RunsCsvLayout& layout) {
  return Stage(name, RunsCsv(results, layout));
}

Status StudyDirectory::StageManifest(const Manifest& manifest,
                                     std::string_view status, int threads) {
  return Stage("manifest.json", manifest.Text(status, threads));
}

Status StudyDirectory::Commit() {
  if (memory_) {
    for (auto& [name, content] : memory_staged_) {
      memory_->Put(name, std::move(content));
    }
    memory_staged_.clear();
    return Status::Ok();
  }
  if (!writes() || !staged_) return Status::Ok();
  Status s = staged_->Commit();
  staged_.reset();
  return s;
}

Status StudyDirectory::Write(const std::string& name,
                             std::string_view content) {
  if (!writes()) return Status::Ok();
  if (memory_) {
    memory_->Put(Entry(name), std::string(content));
    return Status::Ok();
  }
  const fs::path path = dir_ / name;
  if (Status s = EnsureDirectory(path.parent_path()); !s.ok()) return s;
  return WriteFileAtomic(path, content);
}

void StudyDirectory::RemovePartialRuns() {
  if (memory_) memory_->Remove(Entry("runs.partial.csv"));
  if (partial_) partial_->Remove();
  partial_.reset();
}

void StudyDirectory::RemoveEntries() const {
  if (!writes()) return;
  if (memory_) {
    for (const std::string& name : OutputEntries(kind_)) {
      memory_->RemoveTree(Entry(name));
    }
    return;
  }
  std::error_code ec;
  for (const std::string& name : OutputEntries(kind_)) {
    fs::remove_all(dir_ / name, ec);
    fs::remove_all(dir_ / (name + ".tmp"), ec);
  }
}

std::string ManifestStatus(const fs::path& dir, std::string* command) {
  std::string text;
  if (!ReadWholeFile(dir / "manifest.json", text).ok()) return "";
  const nlohmann::json m = nlohmann::json::parse(text, nullptr, false);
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
  return status != m.end() && status->is_string() ? status->get<std::string>()
                                                  : std::string("complete");
}

}  // namespace avoidlab
