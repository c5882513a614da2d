#pragma once

// journal.jsonl: the record of a tuning study, one JSON object per line,
// appended and flushed to disk as each evaluation finishes, so a killed
// study loses at most the evaluation in flight. Line 1 is the header (the
// resolved config and the parameter space); every other line is one
// evaluation. Keys are sorted and numbers are written in shortest
// round-trip form, so the same study writes the same bytes (except each
// evaluation's "timing", which is measured).

#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "avoidlab/common/not_a_number.h"
#include "avoidlab/common/status.h"
#include "avoidlab/study/output_files.h"

namespace avoidlab {

struct EvaluationRecord {
  // "baseline" (the config's values, training runs, search settings),
  // "search", "final_train" (training runs without the search settings) or
  // "validation".
  std::string phase;
  std::string label;         // "baseline" or "tuned" outside the search
  long long index = 0;       // search evaluations 1, 2, ...
  int start = 0;             // which local search (0-based)
  std::vector<double> unit;  // the point in the unit box (search only)
  std::vector<double> physical;
  double objective = 0.0;
  std::vector<std::pair<std::string, double>> terms;  // unweighted losses
  nlohmann::json details = nlohmann::json::object();  // runs, failures, bands
  // Measured, so not reproducible: the "timing" object of the line.
  double wall_seconds = 0.0;
  // CPU time of the runs flown (the whole episodes, on their worker
  // threads) per track-step they served; NaN when nothing was flown.
  double cpu_us_per_track_step = kNaN;

  nlohmann::json ToJson() const;
  static Status FromJson(const nlohmann::json& j, EvaluationRecord& record);
};

class Journal {
 public:
  Journal() = default;
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  ~Journal();

  // A new journal at `path` (which must not exist) with `header` as its
  // first line.
  Status Create(const std::filesystem::path& path,
                const nlohmann::json& header);
  // A new journal kept as the file `name` of `files` (not owned): a study
  // whose output is in memory. Nothing to lock, flush or resume.
  Status Create(OutputFiles* files, std::string name,
                const nlohmann::json& header);
  // An existing journal: its header and evaluations, read without changing
  // the file. A torn last line (a kill during a write) is left out.
  Status Open(const std::filesystem::path& path, nlohmann::json& header,
              std::vector<EvaluationRecord>& records);
  // After Open: cuts the torn last line, if any, so appends continue after
  // the last whole line.
  Status PrepareAppend();
  // Appends one line and flushes it to disk (fsync).
  Status Append(const EvaluationRecord& record);

 private:
  // Takes an exclusive lock on the open file: one process per journal.
  Status Lock();
  Status WriteLine(const nlohmann::json& line);
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
  OutputFiles* memory_ = nullptr;
  std::string memory_name_;
  long whole_bytes_ = -1;  // Open: the bytes up to the last whole line
};

}  // namespace avoidlab
