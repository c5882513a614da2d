#include "avoidlab/database/study_import.h"

#include <fmt/format.h>

#include <algorithm>
#include <sstream>

#include "avoidlab/common/read_file.h"
#include "avoidlab/comparison/declared_tables.h"
#include "avoidlab/record/runs_csv.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

// runs.csv of any layout: the obstacle count and the metrics from its
// header. A file of an earlier build, whose header is the first columns of
// one this build writes (columns are only ever added after the existing
// ones), is read with those columns; the later ones stay empty in the
// database.
Status ReadRuns(const std::string& text, const std::string& source,
                Table& table) {
  const std::string header = text.substr(0, text.find('\n') + 1);
  const std::string earlier = header.substr(0, header.size() - 1) + ",";
  for (int obstacles = 1; obstacles <= 64; ++obstacles) {
    for (bool metrics : {false, true}) {
      for (bool association : {false, true}) {
        const RunsCsvLayout layout{obstacles, metrics, association};
        const std::string full = RunsCsvHeader(layout);
        if (full == header) {
          return ReadTableCsv(RunsSchema(layout), text, source, table);
        }
        if (header.size() > 1 && full.starts_with(earlier)) {
          TableSchema schema = RunsSchema(layout);
          schema.columns.resize(
              std::count(earlier.begin(), earlier.end(), ','));
          return ReadTableCsv(schema, text, source, table);
        }
      }
    }
  }
  return Status::Error(fmt::format(
      "{}:1: not the header of a runs.csv this build writes, nor the first "
      "columns of one (an earlier build's)",
      source));
}

// The journal's evaluations, and its header line (the parameter space,
// objective and runs: what the Optuna export needs beside them).
Status ReadJournal(const std::string& text, const std::string& source,
                   std::vector<EvaluationRecord>& records,
                   std::string& header) {
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) {
      return Status::Error(fmt::format("{}:{}: not JSON", source, number));
    }
    if (j.value("type", "") != "evaluation") {
      if (number == 1) header = line + "\n";
      continue;
    }
    EvaluationRecord r;
    if (Status s = EvaluationRecord::FromJson(j, r); !s.ok()) {
      return Status::Error(
          fmt::format("{}:{}: {}", source, number, s.reason()));
    }
    records.push_back(std::move(r));
  }
  return Status::Ok();
}

}  // namespace

Status ReadStudyFolder(const fs::path& dir, std::string& command,
                       StudyDatabase::Contents& contents) {
  contents = StudyDatabase::Contents{};
  std::string text;
  if (Status s = ReadWholeFile(dir / "manifest.json", text); !s.ok()) {
    return Status::Error(fmt::format(
        "{}: no manifest.json: not the output of an avoidlab command",
        dir.string()));
  }
  contents.manifest = nlohmann::json::parse(text, nullptr, false);
  if (!contents.manifest.is_object() ||
      contents.manifest.value("tool", "") != "avoidlab") {
    return Status::Error(fmt::format(
        "{}/manifest.json: not an avoidlab manifest", dir.string()));
  }
  const nlohmann::json& invocation = contents.manifest["invocation"];
  command = invocation.is_array() && invocation.size() > 1 &&
                    invocation[1].is_string()
                ? invocation[1].get<std::string>()
                : std::string("?");
  contents.status = contents.manifest.value("status", "complete");
  if (ReadWholeFile(dir / "summary.json", text).ok()) {
    contents.summary = nlohmann::json::parse(text, nullptr, false);
  }
  std::vector<fs::path> files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec);
       !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file()) files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& path : files) {
    const fs::path relative = path.lexically_relative(dir);
    const std::string name = path.filename().string();
    const std::string part = relative.parent_path().generic_string();
    const std::string source = path.string();
    if (relative.begin()->string() == "plots") continue;
    const bool top = part.empty();
    if (top && (name == "manifest.json" || name == "summary.json")) continue;
    const bool runs = name == "runs.csv" || name == "runs.partial.csv";
    const TableSchema* declared = nullptr;
    for (const TableSchema* s : DeclaredTables()) {
      if (s->file == name) declared = s;
    }
    const bool textual = name.ends_with(".md") || name.ends_with(".txt") ||
                         name.ends_with(".toml") || name.ends_with(".json");
    if (!runs && !declared && name != "timing.csv" && name != "journal.jsonl" &&
        !textual) {
      continue;
    }
    if (Status s = ReadWholeFile(path, text); !s.ok()) return s;
    if (runs) {
      // A finished study's runs.csv; runs.partial.csv only without one.
      if (name == "runs.partial.csv" &&
          fs::exists(path.parent_path() / "runs.csv")) {
        continue;
      }
      Table table{TableSchema{}};
      if (Status s = ReadRuns(text, source, table); !s.ok()) return s;
      contents.tables.push_back({part, std::move(table)});
    } else if (name == "timing.csv" || declared) {
      Table table{TableSchema{}};
      if (Status s = ReadTableCsv(declared ? *declared : TimingSchema(), text,
                                  source, table);
          !s.ok()) {
        return s;
      }
      contents.tables.push_back({part, std::move(table)});
    } else if (name == "journal.jsonl") {
      StudyDatabase::Contents::PartEvaluations e{part, {}};
      std::string header;
      if (Status s = ReadJournal(text, source, e.records, header); !s.ok()) {
        return s;
      }
      contents.evaluations.push_back(std::move(e));
      if (!header.empty()) {
        contents.files.emplace_back(
            (relative.parent_path() / "journal_header.json").generic_string(),
            header);
      }
    } else {
      contents.files.emplace_back(relative.generic_string(), text);
    }
  }
  return Status::Ok();
}

Status ImportStudyFolder(StudyDatabase& database, const fs::path& dir,
                         long long& id, bool& existed) {
  existed = false;
  std::string command;
  StudyDatabase::Contents contents;
  if (Status s = ReadStudyFolder(dir, command, contents); !s.ok()) return s;
  const std::string directory = StudyDirectoryName(dir);
  std::vector<StudyRow> rows;
  if (Status s = database.List({command, "", directory, 0, {}}, rows);
      !s.ok()) {
    return s;
  }
  for (const StudyRow& row : rows) {
    if (row.directory == directory &&
        row.started_utc == contents.manifest.value("started_utc", "")) {
      existed = true;
      id = row.id;
      return Status::Ok();
    }
  }
  if (Status s =
          database.Begin(command, fs::path(directory).filename().string(),
                         directory, contents.manifest, id);
      !s.ok()) {
    return s;
  }
  contents.note = "imported from " + directory;
  return database.Finish(id, contents);
}

}  // namespace avoidlab
