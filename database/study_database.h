#pragma once

// The study database: one SQLite file that records every study a command
// runs (docs/outputs.md, The study database). A study is a row of
// `studies` (its manifest: config and its hash, git commit and dirty flag,
// version, registered estimators, host, threads, seed and runs; its status
// running, interrupted, complete or failed; its summary), its declared
// tables (runs, timing, trace, series, bands, paired, estimation, ...) as
// rows of one SQL table each, keyed by study and part (a variant, a study
// of a reproduction, a validation), its tuning evaluations with their
// per-run losses, and its text files (report.md, tables.txt, tuned.toml).
//
// Writers are safe at once (WAL, a busy timeout, one transaction each). A
// study killed before it finished stays "running" until the database is
// next opened for writing on its host, which marks it interrupted.

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/database/sqlite.h"
#include "avoidlab/record/table.h"
#include "avoidlab/tuning/journal.h"

namespace avoidlab {

// The schema this build writes and reads; a newer file is refused.
inline constexpr int kStudyDatabaseSchema = 1;
// How long a writer waits for another's lock.
inline constexpr int kStudyDatabaseBusyMs = 20000;

struct StudyRow {
  long long id = 0;
  std::string command, label, directory, status;
  std::string started_utc, finished_utc;
  double wall_seconds = 0.0;
  std::string config_hash, git;
  bool git_dirty = false;
  std::string version, host;
  long long pid = 0, seed = 0, runs = 0, threads = 0;
  nlohmann::json manifest;  // the whole manifest.json
  nlohmann::json summary;   // summary.json (null when there is none)
  std::string note;
};

// One stored table of a study.
struct StoredTable {
  std::string name, part;
  long long rows = 0;
};

struct StudyFilter {
  std::string command;  // empty: any
  std::string status;   // empty: any
  std::string text;     // empty: any; else in the folder or the command line
  long long limit = 0;  // 0: all
  // Config keys and the values they must have ("guidance.law", "ngg").
  std::vector<std::pair<std::string, std::string>> where;
};

class StudyDatabase {
 public:
  // For writing: creates the file (and its folder's schema) when missing,
  // checks the schema, marks this host's dead "running" studies
  // interrupted. For reading: the file must exist.
  static Status Open(const std::string& path, bool write,
                     std::unique_ptr<StudyDatabase>& database,
                     int busy_ms = kStudyDatabaseBusyMs);
  const std::string& path() const { return connection_->path(); }

  // A study starts: its row with status running. `manifest` is the
  // command's manifest (its config, build, host, seed, runs).
  Status Begin(const std::string& command, const std::string& label,
               const std::string& directory, const nlohmann::json& manifest,
               long long& id);
  // A resumed study (mc, reproduce, tune --resume): the latest study of
  // `command` in `directory` runs again (`before` gets its row as it was),
  // or a new one begins (`before` left empty, id 0).
  Status Resume(const std::string& command, const std::string& directory,
                const nlohmann::json& manifest, long long& id,
                StudyRow& before);
  // Everything of the study at once, in one transaction: its final
  // manifest and summary, its status, tables, evaluations and text files
  // (replacing what an earlier Finish of the study stored).
  struct Contents {
    nlohmann::json manifest;
    nlohmann::json summary;
    std::string status;  // complete, interrupted, failed
    std::string note;
    struct PartTable {
      std::string part;
      Table table;
    };
    std::vector<PartTable> tables;
    struct PartEvaluations {
      std::string part;
      std::vector<EvaluationRecord> records;
    };
    std::vector<PartEvaluations> evaluations;
    std::vector<std::pair<std::string, std::string>> files;  // name, text
  };
  Status Finish(long long id, const Contents& contents);
  // Removes a study and everything of it (a command that refused its
  // input after the study began).
  Status Delete(long long id);
  // Marks a study (a command that failed before writing its outputs).
  Status SetStatus(long long id, const std::string& status,
                   const std::string& note);

  Status List(const StudyFilter& filter, std::vector<StudyRow>& rows);
  // `id` names a study (an error naming the file when none has it).
  Status Get(long long id, StudyRow& row);
  Status Tables(long long id, std::vector<StoredTable>& tables);
  // A stored table read back (its schema as stored).
  Status ReadTable(long long id, const std::string& name,
                   const std::string& part, std::optional<Table>& table);
  Status Files(long long id,
               std::vector<std::pair<std::string, std::string>>& files);
  Status Evaluations(long long id, const std::string& part,
                     std::vector<EvaluationRecord>& records);
  // A stored study whole: its row, and its contents as Finish stored them
  // (every table, every part's evaluations, every file).
  Status Load(long long id, StudyRow& row, Contents& contents);

 private:
  explicit StudyDatabase(std::unique_ptr<db::Connection> connection)
      : connection_(std::move(connection)) {}
  Status CreateSchema();
  Status CheckSchema();
  Status MarkDeadStudies();
  Status EnsureTable(const std::string& sql_table, const TableSchema& schema);
  Status DeleteTables(long long id);
  Status PutTable(long long id, const std::string& part, const Table& table);
  std::unique_ptr<db::Connection> connection_;
};

// The SQL column of each of a table's columns: its name, but a name that
// equals an earlier one but for case (SQLite ignores case: runs.csv's
// safety radius d1_m beside the closest approach D1_m) gets "__2".
std::vector<std::string> SqlColumnNames(const TableSchema& schema);

// How the database names a study's folder: absolute, normalised, without
// a trailing slash.
std::string StudyDirectoryName(const std::filesystem::path& dir);

// The default database of an output directory: avoidlab.sqlite beside it
// (results/mc -> results/avoidlab.sqlite).
std::string DefaultStudyDatabase(const std::string& out_dir);

// A 64-bit FNV-1a hash of `text`, 16 hex digits (the config's hash).
std::string TextHash(const std::string& text);

}  // namespace avoidlab
