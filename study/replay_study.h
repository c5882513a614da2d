#pragma once

// `avoidlab replay LOG`: a recorded bearing log replayed open loop through
// the config's estimators (episode/replay.h), into trace.csv, runs.csv with
// the track metrics (errors only where the log has the truth) and
// manifest.json, in a directory or in memory.

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/bearing_log.h"
#include "avoidlab/episode/trace_writer.h"
#include "avoidlab/record/run_record.h"
#include "avoidlab/study/study_directory.h"

namespace avoidlab {

// A log read and checked against the config it replays under.
struct ReplayInput {
  std::string log_name;  // the file, as given
  Config config;
  BearingLog log;
};

// Reads the log at `path`; `resolve` makes the config from `start` (the
// built-in default with the object count and time step the log's header
// states), e.g. by applying the command line. A config that then says
// otherwise than the header is an error naming both; so is every problem
// of the log (parsed with the config's sim.dt and scenario.obstacles, a
// first sighting without a range guess taking `range_guess`, NaN: none).
// Nothing is written; every error is bad input.
Status PrepareReplay(
    const std::string& path,
    const std::function<Status(const Config& start, Config& config)>& resolve,
    double range_guess, ReplayInput& input);

struct ReplayOutcome {
  EpisodeResult result;
  TraceWriter trace;
  bool interrupted = false;  // stop_requested after the replay: nothing written
};

// Replays the input and writes its files into `dir` (committed together).
Status RunReplayStudy(const ReplayInput& input, StudyDirectory& dir,
                      const nlohmann::json& invocation,
                      const std::function<bool()>& stop_requested,
                      ReplayOutcome& outcome);

// "3 row(s) skipped: 2 with a non-finite azimuth or elevation (first at
// line 12), 1 with a non-finite sigma (first at line 40)".
std::string SkippedRowsText(const SkippedRows& skipped);

}  // namespace avoidlab
