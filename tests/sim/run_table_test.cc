#include "sim/run_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace avoidlab {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<std::string> Split(std::string line) {
  if (!line.empty() && line.back() == '\n') line.pop_back();
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

// Column name -> cell of one runs.csv row (reasons without commas only).
std::map<std::string, std::string> Cells(const EpisodeResult& r) {
  const int obstacles = static_cast<int>(r.obstacles.size());
  const std::vector<std::string> names = Split(RunsCsvHeader(obstacles));
  const std::vector<std::string> cells = Split(RunsCsvRow(r));
  EXPECT_EQ(names.size(), cells.size());
  std::map<std::string, std::string> out;
  for (std::size_t c = 0; c < names.size() && c < cells.size(); ++c) {
    out[names[c]] = cells[c];
  }
  return out;
}

EpisodeResult OkRun() {
  EpisodeResult r;
  r.run = 3;
  r.final_time = 40.5;
  r.steps = 2025;
  r.destination_miss = 0.25;
  r.obstacles = {{20.0, 19.0, 30.0, 1.5, -0.5}};
  r.prerun_range_error = {-0.125, 0.0625};
  return r;
}

TEST(RunTable, OkRunWritesEveryNumber) {
  const auto cells = Cells(OkRun());
  EXPECT_EQ(cells.at("status"), "ok");
  EXPECT_EQ(cells.at("final_time_s"), "40.5");
  EXPECT_EQ(cells.at("destination_miss_m"), "0.25");
  EXPECT_EQ(cells.at("D1_over_d"), "0.95");
  EXPECT_EQ(cells.at("est_err_at_closest1_m"), "1.5");
  EXPECT_EQ(cells.at("range_err_at_closest1_m"), "-0.5");
  EXPECT_EQ(cells.at("prerun_range_err_obstacle1"), "-0.125");
  EXPECT_EQ(cells.at("prerun_range_err_destination"), "0.0625");
}

// No pre-run (or truth belief, or a run that ended before the pre-run did):
// the re-initialisation errors do not exist. No estimate at the closest
// approach: neither do its errors.
TEST(RunTable, MissingEstimateQuantitiesAreEmptyCells) {
  EpisodeResult r = OkRun();
  r.prerun_range_error.assign(2, kNaN);
  r.obstacles[0].estimate_error_at_closest = kNaN;
  r.obstacles[0].range_error_at_closest = kNaN;
  const std::string row = RunsCsvRow(r);
  EXPECT_EQ(row.find("nan"), std::string::npos) << row;
  const auto cells = Cells(r);
  EXPECT_EQ(cells.at("prerun_range_err_obstacle1"), "");
  EXPECT_EQ(cells.at("prerun_range_err_destination"), "");
  EXPECT_EQ(cells.at("est_err_at_closest1_m"), "");
  EXPECT_EQ(cells.at("range_err_at_closest1_m"), "");
  EXPECT_EQ(cells.at("D1_m"), "19");
}

// As sim/monte_carlo.cc records a run that threw: nothing was measured.
TEST(RunTable, ExceptionRunHasNoMeasuredNumbers) {
  EpisodeResult r;
  r.run = 7;
  r.status = RunStatus::kFailed;
  r.failure_code = FailureCode::kException;
  r.reason = "exception: std::bad_alloc";
  r.obstacles.resize(2);
  for (ObstacleOutcome& o : r.obstacles) {
    o.safety_radius = 20.0;
    o.closest_approach = kNaN;
  }
  r.destination_miss = kNaN;
  r.prerun_range_error.assign(3, kNaN);
  const std::string row = RunsCsvRow(r);
  EXPECT_EQ(row.find("nan"), std::string::npos) << row;
  const auto cells = Cells(r);
  for (const char* name :
       {"final_time_s", "destination_miss_m", "D1_m", "D1_over_d",
        "t_closest1_s", "est_err_at_closest1_m", "range_err_at_closest1_m",
        "D2_m", "prerun_range_err_obstacle2", "prerun_range_err_destination"}) {
    EXPECT_EQ(cells.at(name), "") << name;
  }
  EXPECT_EQ(cells.at("status"), "failed");
  EXPECT_EQ(cells.at("steps"), "0");
  EXPECT_EQ(cells.at("S1_all"), "0");
  EXPECT_EQ(cells.at("reason"), "\"exception: std::bad_alloc\"");
}

// A non-finite number of the true trajectory was computed (e.g. a drawn
// scenario that is not finite): it is written, not hidden.
TEST(RunTable, ComputedNonFiniteTrajectoryNumbersAreWritten) {
  EpisodeResult r = OkRun();
  r.status = RunStatus::kFailed;
  r.failure_code = FailureCode::kNonFinite;
  r.reason = "the drawn scenario is not finite";
  r.destination_miss = std::numeric_limits<double>::infinity();
  r.obstacles[0].closest_approach = kNaN;
  const auto cells = Cells(r);
  EXPECT_EQ(cells.at("destination_miss_m"), "inf");
  EXPECT_EQ(cells.at("D1_m"), "nan");
  EXPECT_EQ(cells.at("D1_over_d"), "nan");
}

}  // namespace
}  // namespace avoidlab
