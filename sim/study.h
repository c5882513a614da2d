#pragma once

// A Monte Carlo study written to disk: runs.csv (streamed while running as
// runs.partial.csv), summary.json and manifest.json, each written
// atomically, and a progress line on stderr.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sim/config.h"
#include "sim/episode.h"
#include "sim/summary.h"

namespace avoidlab {

struct StudyRequest {
  Config config;
  std::string label;               // shown in the progress line
  std::filesystem::path out_dir;   // empty: write nothing
  bool quiet = false;
  nlohmann::json invocation;       // command and arguments, for the manifest
};

struct StudyOutcome {
  std::vector<EpisodeResult> results;
  StudySummary summary;
  int threads = 1;
  double wall_seconds = 0.0;
};

// Runs the study; a non-ok status means an output file could not be
// written (the runs themselves never abort the study).
Status RunStudy(const StudyRequest& request, StudyOutcome& outcome);

// The manifest of a study (config, seeds, build, host, times).
nlohmann::json MakeManifest(const Config& config,
                            const nlohmann::json& invocation, int threads,
                            const std::string& started,
                            const std::string& finished, double wall_seconds);

}  // namespace avoidlab
