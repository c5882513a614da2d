#include "avoidlab/record/runs_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "avoidlab/common/not_a_number.h"

namespace avoidlab {
namespace {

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
std::map<std::string, std::string> Cells(const EpisodeResult& r,
                                         bool with_metrics = false) {
  const RunsCsvLayout layout{r.obstacle_count(), with_metrics};
  const std::vector<std::string> names = Split(RunsCsvHeader(layout));
  const std::vector<std::string> cells = Split(RunsCsvRow(r, layout));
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
  r.tracks.resize(2);
  r.tracks[0].prerun_range_error = -0.125;
  r.tracks[1].prerun_range_error = 0.0625;
  r.arrival_time = 39.0;
  return r;
}

std::string Row(const EpisodeResult& r, bool with_metrics = false) {
  return RunsCsvRow(r, {r.obstacle_count(), with_metrics});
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
  for (TrackOutcome& t : r.tracks) t.prerun_range_error = kNaN;
  r.obstacles[0].estimate_error_at_closest = kNaN;
  r.obstacles[0].range_error_at_closest = kNaN;
  r.arrival_time = kNaN;
  const std::string row = Row(r);
  EXPECT_EQ(row.find("nan"), std::string::npos) << row;
  const auto cells = Cells(r);
  EXPECT_EQ(cells.at("prerun_range_err_obstacle1"), "");
  EXPECT_EQ(cells.at("prerun_range_err_destination"), "");
  EXPECT_EQ(cells.at("est_err_at_closest1_m"), "");
  EXPECT_EQ(cells.at("range_err_at_closest1_m"), "");
  EXPECT_EQ(cells.at("arrival_time_s"), "");
  EXPECT_EQ(cells.at("D1_m"), "19");
  EXPECT_EQ(cells.at("d1_m"), "20");
}

// A run that threw (UnmeasuredRun, as the Monte Carlo layer records it):
// nothing was measured, but the scenario's safety radius is known.
TEST(RunTable, ExceptionRunHasNoMeasuredNumbers) {
  const EpisodeResult r =
      UnmeasuredRun(7, 2, 20.0, false, "exception: std::bad_alloc");
  const std::string row = Row(r);
  EXPECT_EQ(row.find("nan"), std::string::npos) << row;
  const auto cells = Cells(r);
  for (const char* name :
       {"final_time_s", "destination_miss_m", "D1_m", "D1_over_d",
        "t_closest1_s", "est_err_at_closest1_m", "range_err_at_closest1_m",
        "D2_m", "prerun_range_err_obstacle2", "prerun_range_err_destination",
        "arrival_time_s"}) {
    EXPECT_EQ(cells.at(name), "") << name;
  }
  EXPECT_EQ(cells.at("status"), "failed");
  EXPECT_EQ(cells.at("failure_code"), "exception");
  EXPECT_EQ(cells.at("steps"), "0");
  EXPECT_EQ(cells.at("S1_all"), "0");
  EXPECT_EQ(cells.at("d2_m"), "20");
  EXPECT_EQ(cells.at("reason"), "\"exception: std::bad_alloc\"");
}

// With metrics, such a run measured no metric and counts as diverged.
TEST(RunTable, ExceptionRunWithMetricsCountsAsDiverged) {
  const EpisodeResult r = UnmeasuredRun(7, 1, 20.0, true, "exception: x");
  const auto cells = Cells(r, true);
  EXPECT_EQ(cells.at("ob1_diverged"), "1");
  EXPECT_EQ(cells.at("dest_diverged"), "1");
  EXPECT_EQ(cells.at("ob1_rmse_m"), "");
  EXPECT_EQ(cells.at("dest_within3sigma_x2"), "");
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

// Columns that existed before the safety radius and the arrival time, and
// then the detect-and-avoid measures, were added keep their bytes and
// their places: the header of one obstacle is the earlier one with the new
// columns appended.
TEST(RunTable, HeaderKeepsEveryEarlierColumnInPlace) {
  EXPECT_EQ(
      RunsCsvHeader({1, false}),
      "run,status,final_time_s,steps,destination_miss_m,D1_m,D1_over_d,"
      "t_closest1_s,est_err_at_closest1_m,range_err_at_closest1_m,"
      "prerun_range_err_obstacle1,prerun_range_err_destination,S1_obstacle1,"
      "S2_obstacle1,S3_obstacle1,S4_obstacle1,S5_obstacle1,S1_all,S2_all,"
      "S3_all,S4_all,S5_all,saturated_steps,track_failures,reason,"
      "track_failure_reason,failure_code,d1_m,arrival_time_s,hsep_min1_m,"
      "nmac1,commit1_s,commit_cpa_miss_err1_m,commit_cpa_time_err1_s,"
      "nmac_any,first_avoidance_s,extra_path_m,extra_time_s\n");
  const std::string metrics = RunsCsvHeader({2, true});
  EXPECT_NE(metrics.find(",d1_m,d2_m,arrival_time_s,ob1_rmse_m,"),
            std::string::npos);
  EXPECT_NE(metrics.find(",commit_cpa_time_err2_s,nmac_any,"),
            std::string::npos);
  EXPECT_NE(metrics.find(",ob2_within3sigma_x2,dest_rmse_m,"),
            std::string::npos);
  // The detect-and-avoid measures come after the metrics.
  EXPECT_NE(metrics.find(",dest_within3sigma_x2,hsep_min1_m,"),
            std::string::npos);
  EXPECT_TRUE(metrics.ends_with(",extra_path_m,extra_time_s\n")) << metrics;
  EXPECT_EQ(RunsCsvColumnCount({2, true}), Split(metrics).size());
}

EpisodeResult WithEveryColumn() {
  EpisodeResult r = OkRun();
  r.obstacles.push_back({25.0, 30.5, 31.0, kNaN, 0.5});
  r.tracks.resize(3);
  r.tracks[1].prerun_range_error = kNaN;
  r.status = RunStatus::kFailed;
  r.failure_code = FailureCode::kSolver;
  r.reason = "a \"quoted\", reason";
  r.track_failures = 1;
  r.track_failure_reason = "froze";
  r.saturated_steps = 12;
  r.has_metrics = true;
  r.tracks[0].metrics.rmse = 1.25;
  r.tracks[2].metrics.within_sigma[2][1] = 0.75;
  r.tracks[1].metrics.diverged = 0.0;
  return r;
}

// What RunsCsvRow writes, ParseRunsCsvRow reads back to the same record:
// the same row again, and the same values.
TEST(RunTable, RowsReadBackToTheSameRecord) {
  for (const bool with_metrics : {false, true}) {
    const EpisodeResult r = WithEveryColumn();
    const RunsCsvLayout layout{2, with_metrics};
    std::string row = RunsCsvRow(r, layout);
    row.pop_back();
    EpisodeResult back;
    ASSERT_TRUE(ParseRunsCsvRow(row, layout, back).ok()) << row;
    EXPECT_EQ(RunsCsvRow(back, layout), row + "\n");
    EXPECT_EQ(back.reason, r.reason);
    EXPECT_EQ(back.failure_code, FailureCode::kSolver);
    EXPECT_EQ(back.obstacles[1].safety_radius, 25.0);
    EXPECT_EQ(back.arrival_time, 39.0);
    EXPECT_EQ(back.has_metrics, with_metrics);
    if (with_metrics) {
      EXPECT_EQ(back.tracks[0].metrics.rmse, 1.25);
      EXPECT_EQ(back.tracks[2].metrics.within_sigma[2][1], 0.75);
      EXPECT_EQ(back.tracks[1].metrics.diverged, 0.0);
    }
  }
}

TEST(RunTable, ABadCellIsRefusedNamingItsColumn) {
  const RunsCsvLayout layout{1, false};
  std::string row = RunsCsvRow(OkRun(), layout);
  row.pop_back();
  EpisodeResult back;
  std::string bad = row;
  bad.replace(bad.find("40.5"), 4, "4x.5");
  Status s = ParseRunsCsvRow(bad, layout, back);
  EXPECT_EQ(s.reason(), "column final_time_s: '4x.5' is not a number");
  bad = row;
  bad.replace(bad.find(",ok,"), 4, ",fine,");
  s = ParseRunsCsvRow(bad, layout, back);
  EXPECT_EQ(s.reason(), "column status: 'fine' is not one of its names");
  s = ParseRunsCsvRow(row + ",1", layout, back);
  EXPECT_EQ(s.reason(), "39 fields, expected 38");
}

// The table's typed cells are what a reader of the file gets: the same
// names in the same order, each real the double its cell reads back to
// (NaN for an empty cell), each integer and flag its cell, each text its
// unquoted cell.
TEST(RunTable, TypedCellsAreWhatTheFileReadsBackTo) {
  EpisodeResult missing = OkRun();
  missing.run = 4;
  missing.arrival_time = kNaN;
  missing.tracks[0].prerun_range_error = kNaN;
  EpisodeResult non_finite = OkRun();
  non_finite.run = 5;
  non_finite.status = RunStatus::kFailed;
  non_finite.failure_code = FailureCode::kNonFinite;
  non_finite.reason = "the drawn scenario is not \"finite\"";
  non_finite.destination_miss = std::numeric_limits<double>::infinity();
  non_finite.obstacles[0].closest_approach = kNaN;
  const std::vector<EpisodeResult> results = {
      OkRun(), missing, non_finite,
      UnmeasuredRun(6, 1, 20.0, false, "exception: x")};
  const RunsCsvLayout layout{1, false};
  const Table table = RunsTable(results, layout);
  const std::vector<std::string> names = Split(RunsCsvHeader(layout));
  ASSERT_EQ(table.schema().columns.size(), names.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    const std::vector<std::string> cells =
        Split(RunsCsvRow(results[i], layout));
    ASSERT_EQ(cells.size(), names.size());
    for (std::size_t c = 0; c < names.size(); ++c) {
      const TableColumn& column = table.schema().columns[c];
      EXPECT_EQ(column.name, names[c]);
      const std::string& cell = cells[c];
      const std::string where = names[c] + " of run " + std::to_string(i);
      EXPECT_EQ(table.IsEmpty(i, c), cell.empty()) << where;
      switch (column.type) {
        case CellType::kReal: {
          const double v = table.Number(i, c);
          if (cell.empty() || cell == "nan") {
            EXPECT_TRUE(std::isnan(v)) << where;
          } else {
            EXPECT_EQ(v, std::stod(cell)) << where << ": " << cell;
          }
          break;
        }
        case CellType::kInteger:
          EXPECT_EQ(std::to_string(std::llround(table.Number(i, c))), cell)
              << where;
          break;
        case CellType::kText: {
          std::string unquoted = cell;
          if (unquoted.size() >= 2 && unquoted.front() == '"') {
            unquoted = unquoted.substr(1, unquoted.size() - 2);
            for (std::size_t q = unquoted.find("\"\""); q != std::string::npos;
                 q = unquoted.find("\"\"", q + 1)) {
              unquoted.erase(q, 1);
            }
          }
          EXPECT_EQ(table.TextOf(i, c), unquoted) << where;
          break;
        }
      }
    }
  }
  // With no results, the columns are named and the table is empty.
  const Table none = RunsTable({}, {2, true});
  EXPECT_EQ(none.schema().columns.size(), RunsCsvColumnCount({2, true}));
  EXPECT_EQ(none.rows(), 0u);
}

TEST(RunTable, TimingCsvHasFixedDecimals) {
  EpisodeResult r = OkRun();
  r.run_cpu_seconds = 0.5;
  r.estimator_seconds = 0.25;
  r.track_steps = 1000;
  EXPECT_EQ(TimingCsv({r}),
            "run,run_cpu_s,estimator_s,track_steps,estimator_us_per_track_"
            "step\n3,0.500000,0.250000,1000,250.0000\n");
}

}  // namespace
}  // namespace avoidlab
