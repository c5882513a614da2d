#pragma once

// A Monte Carlo study written to disk: runs.csv (streamed while running as
// runs.partial.csv), summary.json and manifest.json, each written
// atomically, and a progress line on stderr.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sim/config.h"
#include "sim/episode.h"
#include "sim/metrics/series_aggregate.h"
#include "sim/summary.h"

namespace avoidlab {

struct StudyRequest {
  Config config;
  std::string label;              // shown in the progress line
  std::filesystem::path out_dir;  // empty: write nothing
  bool quiet = false;
  nlohmann::json invocation;  // command and arguments, for the manifest
};

struct StudyOutcome {
  std::vector<EpisodeResult> results;  // per-step series released
  StudySummary summary;
  // metrics.enabled: the per-step aggregates across runs.
  std::optional<SeriesAggregate> aggregate;
  int threads = 1;
  double wall_seconds = 0.0;
};

// Runs the study; a non-ok status means an output file could not be
// written (the runs themselves never abort the study). With
// metrics.enabled it also writes series_time.csv, series_tgo.csv (the
// per-step aggregates), timing.csv (wall time per run and per estimator
// step: not deterministic, so never in runs.csv) and the consistency
// verdicts in summary.json.
Status RunStudy(const StudyRequest& request, StudyOutcome& outcome);

// The per-step series are written every this many seconds of flight.
inline constexpr double kSeriesTimeStride = 0.1;
std::string TimingCsv(const std::vector<EpisodeResult>& results);

// The manifest of a study (config, seeds, build, host, times).
nlohmann::json MakeManifest(const Config& config,
                            const nlohmann::json& invocation, int threads,
                            const std::string& started,
                            const std::string& finished, double wall_seconds);

}  // namespace avoidlab
