#include "avoidlab/cli/study_recording.h"

#include <CLI/CLI.hpp>
#include <iostream>

#include "avoidlab/database/study_import.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/monte_carlo.h"

namespace avoidlab {

std::string StudyDatabasePath(const SharedFlags& flags,
                              const std::filesystem::path& out) {
  if (flags.no_db) return "";
  return flags.db.empty() ? DefaultStudyDatabase(out.string()) : flags.db;
}

void AddStudyDatabaseFlags(CLI::App* sub, SharedFlags& flags) {
  CLI::Option* db =
      AddTextOption(sub, "--db", flags.db, "an SQLite file",
                    "Record the study in this database (default: "
                    "avoidlab.sqlite beside --out; docs/outputs.md)")
          ->type_name("FILE");
  sub->add_flag("--no-db", flags.no_db, "Record the study in no database")
      ->excludes(db);
}

StudyRecording::StudyRecording(const SharedFlags& flags,
                               std::string_view command,
                               const std::filesystem::path& out,
                               const Config& config,
                               const nlohmann::json& invocation, bool resume)
    : out_(out) {
  const std::string path = StudyDatabasePath(flags, out);
  if (path.empty()) return;
  std::error_code ec;
  if (flags.db.empty()) {
    // Beside the results, whose folder the command makes anyway.
    const std::filesystem::path parent =
        std::filesystem::path(path).parent_path();
    if (!parent.empty() && !std::filesystem::exists(parent, ec) &&
        std::filesystem::create_directories(parent, ec)) {
      created_dir_ = parent;
    }
  }
  if (!std::filesystem::exists(path, ec)) created_file_ = path;
  if (Status s = StudyDatabase::Open(path, /*write=*/true, database_);
      !s.ok()) {
    Warn(s);
    return;
  }
  const std::string directory = StudyDirectoryName(out);
  const Manifest manifest(config, invocation);
  const nlohmann::json started = manifest.Json(
      "running", StudyThreadCount(config, config.monte_carlo.threads));
  const std::string name(command);
  if (Status s =
          resume
              ? database_->Resume(name, directory, started, id_, resumed_)
              : database_->Begin(
                    name, std::filesystem::path(directory).filename().string(),
                    directory, started, id_);
      !s.ok()) {
    Warn(s);
  }
}

void StudyRecording::SetFallback(std::string status, std::string note) {
  fallback_ = std::move(status);
  note_ = std::move(note);
}

void StudyRecording::Discard() {
  if (!database_) return;
  // A resumed study stays as it was.
  if (Status s = resumed_.id != 0
                     ? database_->SetStatus(id_, resumed_.status, resumed_.note)
                     : database_->Delete(id_);
      !s.ok()) {
    Warn(s);
  }
  database_.reset();
  if (!created_file_.empty()) {
    std::error_code ec;
    for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
      std::filesystem::remove(created_file_.string() + suffix, ec);
    }
    if (!created_dir_.empty()) std::filesystem::remove(created_dir_, ec);
  }
}

void StudyRecording::Warn(const Status& s) {
  std::cerr << ProgramName() << ": warning: the study database: " << s.reason()
            << "; the study's folder is written as usual\n";
  database_.reset();
}

StudyRecording::~StudyRecording() {
  if (!database_ || id_ == 0) return;
  std::string command;
  StudyDatabase::Contents contents;
  const Status read = ReadStudyFolder(out_, command, contents);
  if (!read.ok() || contents.status == "running") {
    // No finished output (a failure, an interrupted comparison): the
    // status the command said, and what is there.
    contents.status = fallback_;
    contents.note =
        read.ok() ? note_ : note_ + (note_.empty() ? "" : "; ") + read.reason();
  }
  if (Status s = database_->Finish(id_, contents); !s.ok()) {
    // Its status at least, if the database takes that.
    (void)database_->SetStatus(
        id_, contents.status, "its outputs could not be stored: " + s.reason());
    Warn(s);
  }
}

}  // namespace avoidlab
