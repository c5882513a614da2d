#pragma once

// The files of one command's output in one directory (--out), owned by one
// type: which entries each command writes there, the --out policy,
// manifest.json (written first with status "running", replaced at the
// end), runs.csv and the runs.partial.csv it is streamed to, summary.json,
// the per-variant and per-study folders, what --resume finds, and the
// "interrupted" marker. Every file is written atomically (temporary file,
// then rename); the final set of a study is staged and renamed together,
// manifest last, so a directory that holds runs.csv holds its complete set.
// Over OutputFiles (study/output_files.h) the same files, byte for byte,
// are kept in memory instead (the Python package); the --out policy and
// --resume do not apply there.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/atomic_files.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/output_files.h"

namespace avoidlab {

struct Config;

// The commands that write a directory.
enum class OutputKind { kRun, kMc, kReproduce, kTune, kCompare, kReplay };

// "run", "mc", ...: the command's name, recorded in its manifest.
std::string_view OutputCommand(OutputKind kind);

// The entries (files and folders) a command writes into its directory:
// what the --out policy replaces, and all it replaces.
std::vector<std::string> OutputEntries(OutputKind kind);

// What --resume finds in a study's directory: nothing (start afresh), the
// whole rows of runs.partial.csv, or a complete runs.csv.
struct ResumeState {
  RunsCsvRows done;
  bool complete = false;
};

class StudyDirectory {
 public:
  // Writes nothing: a study run for its results only.
  StudyDirectory() = default;
  StudyDirectory(std::filesystem::path dir, OutputKind kind);
  // The files go to `files` (not owned), below `prefix` ("table2_dgg/").
  StudyDirectory(OutputFiles* files, OutputKind kind, std::string prefix = {});
  StudyDirectory(StudyDirectory&&) noexcept;
  StudyDirectory& operator=(StudyDirectory&&) noexcept;
  ~StudyDirectory();

  bool writes() const { return !dir_.empty() || memory_ != nullptr; }
  // The directory (empty in memory: messages name Entry("")).
  const std::filesystem::path& path() const { return dir_; }
  // The files in memory, or null for a directory on disk.
  OutputFiles* memory() const { return memory_; }
  // `name` inside this output: a path on disk, the file's name in memory.
  std::string Entry(const std::string& name) const;
  OutputKind kind() const { return kind_; }

  // The folder of one study inside this one (reproduce: table2_dgg/), a
  // study directory of its own.
  StudyDirectory Study(const std::string& name) const;

  // The --out policy, checked before any work (refusals are bad input):
  // - a missing or empty directory is used as it is;
  // - a finished output of the same command (its manifest.json says so) is
  //   replaced: the entries the command writes are removed first, any
  //   other file is kept;
  // - an unfinished study of the same command (status running or
  //   interrupted) is refused, since --resume continues it; `force` starts
  //   over;
  // - any other non-empty directory is refused; `force` writes there
  //   anyway, removing only the command's entries.
  Status Prepare(bool force) const;
  // --resume DIR: DIR holds an output of this command (any status).
  Status CheckResumable() const;
  // What DIR holds of a study of `config` with runs.csv columns `layout`.
  // Refuses a study of another config or another build, naming the first
  // difference, and a runs file that does not read back.
  Status LoadResume(const Config& config, const RunsCsvLayout& layout,
                    ResumeState& state) const;

  // Creates the directory and writes manifest.json now (the first file of
  // a study, so a killed one is recognised and resumed).
  Status WriteManifest(const Manifest& manifest, std::string_view status,
                       int threads);

  // runs.partial.csv: created with the header of `layout`, or continued
  // after the `keep_bytes` of header and whole rows a resume found (0:
  // create). Rows are appended as runs finish (one write each), so an
  // interrupted or killed study keeps every whole row.
  Status OpenPartialRuns(const RunsCsvLayout& layout, long long keep_bytes);
  // One whole row of that layout (RunsCsvRow), newline included.
  Status AppendPartialRow(std::string_view row);
  void ClosePartialRuns();

  // The final set, renamed together by Commit (in the order staged; stage
  // the manifest last). `name` is relative to the directory and may name a
  // file in a folder of it (variants/x/runs.csv).
  Status Stage(const std::string& name, std::string_view content);
  Status StageRuns(const std::string& name,
                   const std::vector<EpisodeResult>& results,
                   const RunsCsvLayout& layout);
  Status StageManifest(const Manifest& manifest, std::string_view status,
                       int threads);
  // Renames the staged set.
  Status Commit();
  // One file written now, atomically (the tuning study's validation runs,
  // before the journal line that records them).
  Status Write(const std::string& name, std::string_view content);
  // The study is complete: runs.partial.csv goes.
  void RemovePartialRuns();

  // A write that failed half-way: removes the command's entries.
  void RemoveEntries() const;

 private:
  std::filesystem::path dir_;
  OutputFiles* memory_ = nullptr;
  std::string prefix_;  // in memory: the folder of this output, "" or "x/"
  std::vector<std::pair<std::string, std::string>> memory_staged_;
  OutputKind kind_ = OutputKind::kMc;
  std::unique_ptr<PartialRunsFile> partial_;
  std::unique_ptr<StagedFiles> staged_;
};

// The status recorded in DIR/manifest.json ("running", "interrupted",
// "complete", "failed"; "complete" for a manifest without one), or empty
// when DIR has no avoidlab manifest. `command` receives its command.
std::string ManifestStatus(const std::filesystem::path& dir,
                           std::string* command = nullptr);

}  // namespace avoidlab
