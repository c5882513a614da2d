#pragma once

// An output directory read as a study of the database: its manifest.json
// and summary.json, every declared table found in it (runs.csv or
// runs.partial.csv, timing.csv, trace.csv, the series, bands.csv,
// paired.csv, gap.csv, estimation.csv, daa.csv; at the top and in the
// folders of variants,
// studies, validations and tuning studies, each folder its own part), the
// tuning journals' evaluations (and each journal's header line, as the
// file journal_header.json of its folder), and the text files (report.md,
// tables.txt, tuned.toml, the folders' summaries and manifests,
// tracebacks.txt). The
// commands record their outputs this way, and `avoidlab studies import`
// brings in the folders of earlier studies.

#include <filesystem>
#include <string>

#include "avoidlab/database/study_database.h"

namespace avoidlab {

// `command` from the manifest (run, mc, reproduce, tune, compare, replay);
// the contents' status is the manifest's (complete when it has none).
Status ReadStudyFolder(const std::filesystem::path& dir, std::string& command,
                       StudyDatabase::Contents& contents);

// Records the folder as a new study (Begin, then Finish with its contents);
// a folder already recorded (the same directory and start time) is left
// as it is, `existed` set and `id` its study.
Status ImportStudyFolder(StudyDatabase& database,
                         const std::filesystem::path& dir, long long& id,
                         bool& existed);

}  // namespace avoidlab
