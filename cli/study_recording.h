#pragma once

// A command's study in the study database (database/study_database.h):
// it begins, status running, once the command's input is checked and its
// --out prepared, and it finishes, when the recording goes out of scope,
// from what the command wrote in --out (database/study_import.h) with the
// status of that folder's manifest; without a finished manifest, with the
// fallback (failed, unless the command says interrupted). The database is
// never why a command fails: one that cannot be opened or written is said
// once on stderr, and the folder is written as usual. --db FILE names
// another database, --no-db records nothing.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "avoidlab/cli/shared_flags.h"
#include "avoidlab/database/study_database.h"

namespace avoidlab {

class StudyRecording {
 public:
  // `resume`: the command continues the study in `out` (its latest study
  // there runs again).
  StudyRecording(const SharedFlags& flags, std::string_view command,
                 const std::filesystem::path& out, const Config& config,
                 const nlohmann::json& invocation, bool resume = false);
  ~StudyRecording();
  StudyRecording(const StudyRecording&) = delete;
  StudyRecording& operator=(const StudyRecording&) = delete;

  // The status recorded when the folder has no finished manifest.
  void SetFallback(std::string status, std::string note = {});
  // The command refused its input after all (exit 2): nothing of the study
  // stays, and a database file this recording made is removed.
  void Discard();

 private:
  void Warn(const Status& s);
  std::unique_ptr<StudyDatabase> database_;
  long long id_ = 0;
  std::filesystem::path out_;
  std::filesystem::path created_file_, created_dir_;
  std::string fallback_ = "failed", note_;
  StudyRow resumed_;  // the resumed study as it was (id 0: a new one)
};

// The database a command records in: --db, else avoidlab.sqlite beside
// `out`; empty with --no-db.
std::string StudyDatabasePath(const SharedFlags& flags,
                              const std::filesystem::path& out);

// --db FILE and --no-db on a subcommand that records its study.
void AddStudyDatabaseFlags(CLI::App* subcommand, SharedFlags& flags);

}  // namespace avoidlab
