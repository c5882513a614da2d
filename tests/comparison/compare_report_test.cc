// The robust efficiency metrics of the compare report on a synthetic
// estimator with planted lost runs: the per-run median and 90th percentile
// ignore them, the count above 10x finds them, and RMSE / sqrt CRLB is set
// by them alone.

#include "avoidlab/comparison/compare_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace avoidlab {
namespace {

// One run on one obstacle whose error is `ratio` times the bound (4 m at
// 5 s to go, 0.5 m at the closest approach).
EpisodeResult PlantedRun(std::uint64_t index, double ratio) {
  EpisodeResult r;
  r.run = index;
  ObstacleOutcome o;
  o.safety_radius = 20.0;
  o.closest_approach = 40.0;
  r.obstacles.push_back(o);
  r.has_metrics = true;
  r.tracks.resize(2);
  TrackMetrics& m = r.tracks[0].metrics;
  m.crlb_tgo5 = 4.0;
  m.error_tgo5 = ratio * 4.0;
  m.crlb_bearings_only_tgo5 = 5.0;
  m.crlb_closest = 0.5;
  m.error_closest = ratio * 0.5;
  return r;
}

TEST(CompareReport, PerRunRatiosIgnoreAndCountPlantedLostRuns) {
  ComparePlan plan;
  plan.base.scenario.obstacles = 1;
  plan.baseline = "planted";
  plan.variants.resize(1);
  plan.variants[0].name = "planted";
  plan.variants[0].config = plan.base;
  CompareOutcome outcome;
  outcome.runs = 200;
  outcome.variants.resize(1);
  VariantOutcome& v = outcome.variants[0];
  v.name = "planted";
  // Ratios 0.5, 0.505, ..., 1.495 (a spread with median 0.9975 and 90th
  // percentile 1.3955 over the 200), 4 of them replaced by 1000x.
  for (int i = 0; i < 200; ++i) {
    const double ratio = 0.5 + 0.005 * i;
    v.results.push_back(PlantedRun(i, ratio));
  }
  for (int i : {3, 77, 150, 199}) {
    v.results[i] = PlantedRun(i, 1000.0);
  }
  v.aggregate.emplace(2, plan.base);

  const CompareTables t = BuildTables(plan, outcome);
  const MomentRow* tgo5 = nullptr;
  const MomentRow* closest = nullptr;
  for (const MomentRow& r : t.moments) {
    if (r.object != "obstacle1") continue;
    if (r.moment == "time-to-go 5 s") tgo5 = &r;
    if (r.moment == "closest approach") closest = &r;
  }
  ASSERT_NE(tgo5, nullptr);
  ASSERT_NE(closest, nullptr);
  for (const MomentRow* r : {tgo5, closest}) {
    EXPECT_EQ(r->runs, 200);
    EXPECT_EQ(r->ratio_above10, 4) << r->moment;
    // Replacing 4 of 200 values by large ones moves the median by at most
    // two order statistics (0.01) and the 90th percentile by at most four
    // (0.02): it stays near the clean spread's 0.9975 and 1.3955.
    EXPECT_NEAR(r->ratio_median, 0.9975, 0.011) << r->moment;
    EXPECT_NEAR(r->ratio_p90, 1.3955, 0.021) << r->moment;
    // The classic ratio is dominated by the 4 runs: sqrt(4e6 / 200) = 141.
    EXPECT_GT(r->efficiency, 100.0) << r->moment;
  }
  EXPECT_EQ(tgo5->bearings_only_runs, 200);
  EXPECT_DOUBLE_EQ(tgo5->bearings_only_bound, 5.0);
  EXPECT_EQ(closest->bearings_only_runs, 0);

  // The report and summary.json carry the same numbers.
  const std::string md = ReportMarkdown(plan, outcome, t);
  EXPECT_NE(md.find("runs > 10x"), std::string::npos);
  const nlohmann::json j = CompareSummaryJson(plan, outcome, t);
  bool found = false;
  for (const auto& row : j["accuracy"]) {
    if (row["object"] == "obstacle1" && row["moment"] == "time-to-go 5 s") {
      found = true;
      EXPECT_EQ(row["ratio_above10"], 4);
      EXPECT_DOUBLE_EQ(row["ratio_median"].get<double>(), tgo5->ratio_median);
    }
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace avoidlab
