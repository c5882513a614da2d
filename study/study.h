#pragma once

// A Monte Carlo study (`mc`, each study of `reproduce`) written to its study
// directory (study/study_directory.h): runs.csv (streamed while running as
// runs.partial.csv), summary.json and manifest.json, and a progress line on
// stderr.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/metrics/series_aggregate.h"
#include "avoidlab/record/run_record.h"
#include "avoidlab/study/summary.h"

namespace avoidlab {

class OutputFiles;  // study/output_files.h (the Python package's)

struct StudyRequest {
  Config config;
  std::string label;              // shown in the progress line
  std::filesystem::path out_dir;  // empty: write nothing
  bool quiet = false;
  nlohmann::json invocation;  // command and arguments, for the manifest
  // Continue the study in out_dir from its runs.partial.csv (or take a
  // finished one's runs.csv as it is).
  bool resume = false;
  // Read before each run starts (default: Ctrl-C or SIGTERM arrived).
  std::function<bool()> stop_requested;
  // Called (serialised, from a worker thread) with the runs done so far
  // and the study's total, beside the progress line.
  std::function<void(long long done, long long total)> on_progress = {};
  // Keep the files here instead of a directory, out_dir naming their
  // folder ("" for the top; "table2_dgg" inside a reproduction).
  OutputFiles* memory = nullptr;
};

struct StudyOutcome {
  std::vector<EpisodeResult> results;  // per-step series released
  StudySummary summary;
  // metrics.enabled: the per-step aggregates across runs.
  std::optional<SeriesAggregate> aggregate;
  int threads = 1;
  double wall_seconds = 0.0;
  // Stopped before every run was done: `results` holds the finished runs.
  bool interrupted = false;
  long long resumed_runs = 0;  // taken from an earlier partial file
  // What summary.json holds (when the study writes its files).
  nlohmann::json summary_json;
};

// Runs the study. manifest.json is written first, with status "running";
// runs stream into runs.partial.csv. At the end runs.csv, summary.json and
// manifest.json ("complete") appear together, or (stopped) summary.json
// and manifest.json marked "interrupted" beside runs.partial.csv. A non-ok
// status means a file could not be written (the study stops at the first
// failed write; whole rows stay in runs.partial.csv) or, with resume, that
// out_dir does not hold a resumable study of this config, or that the
// memory preflight refuses the config (both bad_input). The runs
// themselves never abort the study. With metrics.enabled it also
// writes series_time.csv, series_tgo.csv (the per-step aggregates),
// timing.csv (wall time per run and per estimator step: not
// deterministic, so never in runs.csv) and the consistency verdicts in
// summary.json.
Status RunStudy(const StudyRequest& request, StudyOutcome& outcome,
                bool* bad_input = nullptr);

// The per-step series are written every this many seconds of flight.
inline constexpr double kSeriesTimeStride = 0.1;
// kSeriesTimeStride in steps of `dt` (at least 1).
int SeriesTimeStride(double dt);

}  // namespace avoidlab
