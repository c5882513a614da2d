#pragma once

// A recorded bearing log (docs/replay.md): one CSV row per (time, object)
// with the bearing, its sigma, and the UAV state of that step; optionally
// the known acceleration, the range guess of a first sighting and the
// object's true position. The parser turns it into the steps of the sim's
// time grid (k = round(t / sim.dt)), one sighting slot per object.
// Structural errors reject the whole log with "FILE:LINE: what"; a row
// whose bearing or sigma is not finite is skipped and counted (a real
// camera drops such a frame).

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/status.h"
#include "avoidlab/episode/measurement_source.h"
#include "avoidlab/record/table.h"

namespace avoidlab {

// The columns the parser knows, in the order `run --record-log` writes
// them. Required: t, object, azimuth, elevation and the UAV state.
inline constexpr std::array<std::string_view, 18> kBearingLogColumns = {
    "t",      "object", "azimuth", "elevation", "sigma",   "range_guess",
    "uav_x",  "uav_y",  "uav_z",   "uav_vx",    "uav_vy",  "uav_vz",
    "uav_ax", "uav_ay", "uav_az",  "truth_x",   "truth_y", "truth_z"};

// The log's declared table (record/table.h): kBearingLogColumns with their
// units and meanings, as `run --record-log` writes them.
const TableSchema& BearingLogSchema();

// The id of object j of a log with `obstacles` obstacles: "obstacle1", ...,
// then "destination" (the sim's object order).
std::string BearingLogObjectId(int object, int obstacles);

// One step of the grid that has at least one row.
struct LoggedStep {
  long long k = 0;
  long long line = 0;  // its first row
  UavState uav;
  // The logged acceleration over [t, t + dt] (uav_ax..az), if the log has it.
  std::optional<Eigen::Vector3d> acceleration;
  std::vector<std::optional<Sighting>> sightings;  // one slot per object
};

struct BearingLogOptions {
  double dt = 0.02;   // sim.dt: the time grid
  int obstacles = 1;  // scenario.obstacles: obstacle1..N and destination
  // The range guess of a first sighting whose row has none (NaN: such a
  // row is an error).
  double default_range_guess = std::numeric_limits<double>::quiet_NaN();
  long long max_step = 1000000;  // a larger step index is rejected
};

// Rows skipped, not rejected, and the first line of each kind (0: none).
struct SkippedRows {
  long long bearing_not_finite = 0;
  long long sigma_not_finite = 0;
  long long first_bearing_line = 0;
  long long first_sigma_line = 0;
  long long total() const { return bearing_not_finite + sigma_not_finite; }
};

struct BearingLog {
  int obstacles = 0;
  std::vector<LoggedStep> steps;  // increasing k
  // Per object (obstacles first, then the destination): the range guess of
  // its first sighting (NaN when never sighted) and its true position when
  // the log has the truth columns for it.
  std::vector<double> range_guesses;
  std::vector<std::optional<Eigen::Vector3d>> truth;
  bool has_acceleration = false;
  SkippedRows skipped;

  int object_count() const { return obstacles + 1; }
};

// What the first line of a log written by `avoidlab run --record-log` says
// of the run that wrote it (BearingLogHeaderLine): its object count and
// time step, so the log replays as it is. Each is empty when the log has no
// such line (a log from another source).
struct BearingLogHeader {
  std::optional<int> obstacles;  // scenario.obstacles
  std::optional<double> dt;      // sim.dt [s]
};
inline constexpr std::string_view kBearingLogHeaderPrefix =
    "# avoidlab bearing log";
// "# avoidlab bearing log (docs/replay.md): scenario.obstacles = 2, sim.dt =
// 0.02" (shortest round-trip dt).
std::string BearingLogHeaderLine(int obstacles, double dt);
// Reads the header from the first line of `text`. A first line that starts
// with kBearingLogHeaderPrefix but whose values do not parse is an error
// "NAME:1: ..."; any other first line is no header.
Status ParseBearingLogHeader(std::string_view text, const std::string& name,
                             BearingLogHeader& header);

// Parses the text of a log; `name` prefixes every message ("FILE:LINE: ").
Status ParseBearingLog(std::string_view text, const std::string& name,
                       const BearingLogOptions& options, BearingLog& log);
// The text of the file `path`, which must be a regular file.
Status ReadBearingLogText(const std::filesystem::path& path, std::string& text);
// ReadBearingLogText, then ParseBearingLog.
Status ReadBearingLog(const std::filesystem::path& path,
                      const BearingLogOptions& options, BearingLog& log);

}  // namespace avoidlab
