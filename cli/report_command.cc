// `avoidlab report STUDY --html FILE`: the study (a folder, or an id of the
// study database) as one self-contained HTML page (html_report/).

#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <filesystem>
#include <iostream>

#include "avoidlab/cli/commands.h"
#include "avoidlab/database/study_import.h"
#include "avoidlab/html_report/html_report.h"
#include "avoidlab/study/atomic_files.h"
#include "avoidlab/study/manifest.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

// --html FILE: a file, in a folder that exists.
Status CheckHtmlTarget(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    return Status::Error(
        fmt::format("--html {}: is a directory", path.string()));
  }
  const fs::path parent = path.has_parent_path() ? path.parent_path() : ".";
  if (!fs::is_directory(parent, ec)) {
    return Status::Error(fmt::format("--html {}: no directory {}",
                                     path.string(), parent.string()));
  }
  return Status::Ok();
}

// STUDY: a study folder, else a positive integer: a study id.
Status LoadStudy(const ReportFlags& flags, ReportStudy& study) {
  std::error_code ec;
  if (fs::is_directory(flags.study, ec)) {
    if (Status s = ReadStudyFolder(flags.study, study.command, study.contents);
        !s.ok()) {
      return s;
    }
    study.directory = StudyDirectoryName(flags.study);
    study.label = fs::path(study.directory).filename().string();
    study.status = study.contents.status;
    return Status::Ok();
  }
  long long id = 0;
  const char* end = flags.study.data() + flags.study.size();
  const auto [ptr, error] = std::from_chars(flags.study.data(), end, id);
  if (flags.study.empty() || error != std::errc() || ptr != end || id < 1) {
    return Status::Error(fmt::format(
        "STUDY {}: neither a study folder nor a study id (`avoidlab studies` "
        "lists the ids)",
        flags.study));
  }
  const std::string path =
      flags.db.empty() ? DefaultStudyDatabase("results/study") : flags.db;
  std::unique_ptr<StudyDatabase> database;
  if (Status s = StudyDatabase::Open(path, /*write=*/false, database);
      !s.ok()) {
    return s;
  }
  StudyRow row;
  if (Status s = database->Load(id, row, study.contents); !s.ok()) return s;
  study.id = row.id;
  study.command = row.command;
  study.label = row.label;
  study.directory = row.directory;
  study.status = row.status;
  return Status::Ok();
}

}  // namespace

int ReportCommand(const ReportFlags& flags) {
  if (Status s = CheckHtmlTarget(flags.html); !s.ok()) return BadInput(s);
  ReportStudy study;
  if (Status s = LoadStudy(flags, study); !s.ok()) return BadInput(s);
  const std::string html =
      HtmlReport(study, UtcTimestamp(std::chrono::system_clock::now()));
  if (Status s = WriteFileAtomic(flags.html, html); !s.ok()) {
    return Failure(s);
  }
  std::cout << fmt::format("wrote {} ({:.0f} KiB): {} {} ({}), offline\n",
                           flags.html, html.size() / 1024.0, study.command,
                           study.label, study.status);
  return kExitOk;
}

}  // namespace avoidlab
