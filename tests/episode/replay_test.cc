// The replay of a bearing log: a recorded episode replays to the very
// estimates of the episode; missing steps are predicted through with the
// UAV flying on; without truth columns the errors are absent.

#include "avoidlab/episode/replay.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/episode/bearing_log.h"
#include "avoidlab/episode/bearing_log_recorder.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/episode/observer_fan_out.h"
#include "avoidlab/episode/trace_writer.h"
#include "avoidlab/metrics/track_metrics_recorder.h"

namespace avoidlab {
namespace {

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The first `cells` cells of a CSV line.
std::string Cells(const std::string& line, int cells) {
  std::size_t end = 0;
  for (int c = 0; c < cells && end != std::string::npos; ++c) {
    end = line.find(',', end == 0 ? 0 : end + 1);
  }
  return line.substr(0, end);
}

BearingLog ParseOrDie(const std::string& text, const Config& config) {
  BearingLogOptions options;
  options.dt = config.sim.dt;
  options.obstacles = config.scenario.obstacles;
  BearingLog log;
  const Status s = ParseBearingLog(text, "recorded", options, log);
  EXPECT_TRUE(s.ok()) << s.reason();
  return log;
}

TEST(Replay, ARecordedEpisodeReplaysToTheSameEstimates) {
  for (const char* kind : {"spherical_ekf", "cartesian_ekf"}) {
    Config config;
    config.scenario.obstacles = 2;
    config.estimator.obstacles = kind;
    config.estimator.destination = kind;
    TraceWriter run_trace;
    BearingLogRecorder recorder(config.sim.dt);
    ObserverFanOut both{&run_trace, &recorder};
    const EpisodeResult run = RunEpisode(config, 7, 2, &both);
    ASSERT_EQ(run.status, RunStatus::kOk);

    const BearingLog log = ParseOrDie(recorder.csv(), config);
    TraceWriter replay_trace;
    const EpisodeResult replay = ReplayLog(config, log, &replay_trace);
    ASSERT_EQ(replay.status, RunStatus::kOk) << replay.reason;

    // Every replayed row is the run's row up to the guidance columns (the
    // last nine), header included; the log covers the tracked steps.
    const std::vector<std::string> a = Lines(run_trace.csv());
    const std::vector<std::string> b = Lines(replay_trace.csv());
    ASSERT_EQ(static_cast<long long>(b.size()) - 1,
              static_cast<long long>(log.steps.size()));
    ASSERT_LE(b.size(), a.size());
    const int columns = 10 + 15 * 3;  // UAV, command and three objects
    ASSERT_GT(b.size(), 1000u);
    for (std::size_t i = 0; i < b.size(); ++i) {
      ASSERT_EQ(Cells(a[i], columns), Cells(b[i], columns)) << "row " << i;
    }
    ASSERT_EQ(replay.tracks.size(), run.tracks.size());
    for (std::size_t j = 0; j < run.tracks.size(); ++j) {
      EXPECT_EQ(replay.tracks[j].prerun_range_error,
                run.tracks[j].prerun_range_error);
    }
  }
}

// A log of obstacle1 and the destination at steps 0 and 10 only, without
// acceleration columns: the UAV turns at (v10 - v0) / (10 dt) in between.
std::string GapLog(bool truth) {
  const Eigen::Vector3d obstacle(400, 10, -5), destination(600, 0, 0);
  const Eigen::Vector3d v0(10, 0, 0), v10(10, 2, 0);
  std::string text = fmt::format(
      "t,object,azimuth,elevation,range_guess,uav_x,uav_y,uav_z,uav_vx,uav_vy,"
      "uav_vz{}\n",
      truth ? ",truth_x,truth_y,truth_z" : "");
  for (const auto& [k, x, v] :
       {std::tuple{0, Eigen::Vector3d(0, 0, 0), v0},
        std::tuple{10, Eigen::Vector3d(2, 0.2, 0), v10}}) {
    for (const auto& [id, p] : {std::pair{"obstacle1", obstacle},
                                std::pair{"destination", destination}}) {
      const Eigen::Vector2d b = BearingOf<double>(p - x);
      text +=
          fmt::format("{},{},{},{},450,{},{},{},{},{},{}", FormatReal(k * 0.02),
                      id, FormatReal(b(0)), FormatReal(b(1)), x.x(), x.y(),
                      x.z(), v.x(), v.y(), v.z());
      text += truth ? fmt::format(",{},{},{}\n", p.x(), p.y(), p.z()) : "\n";
    }
  }
  return text;
}

// Records the trace rows and the metrics of a replay.
struct ReplayRecord {
  std::vector<std::string> trace;
  EpisodeResult result;  // with the track metrics
};
ReplayRecord Replay(const std::string& text, const Config& config) {
  const BearingLog log = ParseOrDie(text, config);
  TraceWriter trace;
  TrackMetricsRecorder metrics(config);
  ObserverFanOut both{&trace, &metrics};
  ReplayRecord r;
  r.result = ReplayLog(config, log, &both);
  metrics.StoreMetrics(r.result);
  DropMetricsWithoutTruth(log, r.result);
  r.trace = Lines(trace.csv());
  return r;
}

TEST(Replay, MissingStepsArePredictedThrough) {
  Config config;
  const ReplayRecord r = Replay(GapLog(true), config);
  ASSERT_EQ(r.result.status, RunStatus::kOk) << r.result.reason;
  ASSERT_EQ(r.trace.size(), 12u);  // header and steps 0..10
  EXPECT_EQ(r.result.steps, 10);
  // Step 5, mid-gap: v = v0 + a 5 dt with a = (0, 2, 0) / 0.2 s; the command
  // columns a_y, a_z show that acceleration.
  std::istringstream row(r.trace[6]);
  std::vector<double> cells;
  for (std::string cell; std::getline(row, cell, ',');) {
    cells.push_back(cell.empty() || cell == "prerun" ? 0.0 : std::stod(cell));
  }
  EXPECT_NEAR(cells[0], 0.1, 1e-12);   // t
  EXPECT_NEAR(cells[5], 10.0, 1e-12);  // u
  EXPECT_NEAR(cells[6], 1.0, 1e-12);   // v
  EXPECT_NEAR(cells[8], 10.0, 1e-12);  // a_y
  EXPECT_NEAR(cells[3], 0.05, 1e-12);  // y = a_y t^2 / 2
  // The tracks ran over the gap: the estimate at step 10 is there.
  EXPECT_FALSE(Cells(r.trace[11], 16).ends_with(","));
}

TEST(Replay, WithoutTruthTheErrorsAreAbsent) {
  Config config;
  const ReplayRecord with = Replay(GapLog(true), config);
  const ReplayRecord without = Replay(GapLog(false), config);
  ASSERT_EQ(without.result.status, RunStatus::kOk);
  ASSERT_EQ(with.trace.size(), without.trace.size());
  // The estimates are the same; the truth and error cells are empty.
  for (std::size_t i = 1; i < with.trace.size(); ++i) {
    EXPECT_EQ(Cells(with.trace[i], 10), Cells(without.trace[i], 10));
  }
  EXPECT_TRUE(Cells(without.trace[5], 13).ends_with(",,,"));
  EXPECT_FALSE(Cells(with.trace[5], 13).ends_with(","));
  EXPECT_TRUE(std::isnan(without.result.tracks[0].metrics.error_prerun_end));
  EXPECT_TRUE(std::isnan(without.result.tracks[1].metrics.diverged));
  EXPECT_FALSE(std::isnan(with.result.tracks[1].metrics.diverged));
  EXPECT_TRUE(std::isnan(without.result.obstacles[0].closest_approach));
  EXPECT_TRUE(std::isfinite(with.result.obstacles[0].closest_approach));
}

}  // namespace
}  // namespace avoidlab
