#include "avoidlab/study/summary.h"

#include <gtest/gtest.h>

namespace avoidlab {
namespace {

TEST(Summary, WilsonIntervalKnownValues) {
  // 50 of 100: Wilson 95 % = [40.38, 59.62] %.
  const Proportion p = WilsonProportion(50, 100);
  EXPECT_NEAR(p.percent, 50.0, 1e-12);
  EXPECT_NEAR(p.lo, 40.383, 1e-3);
  EXPECT_NEAR(p.hi, 59.617, 1e-3);
  // 0 of 1000: lower bound 0, upper bound 0.38 %.
  const Proportion z = WilsonProportion(0, 1000);
  EXPECT_NEAR(z.lo, 0.0, 1e-12);
  EXPECT_NEAR(z.hi, 0.383, 1e-3);
}

TEST(Summary, QuantilesOfKnownSample) {
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);
  const Distribution d = Describe(v);
  EXPECT_DOUBLE_EQ(d.min, 0.0);
  EXPECT_DOUBLE_EQ(d.median, 50.0);
  EXPECT_DOUBLE_EQ(d.p05, 5.0);
  EXPECT_DOUBLE_EQ(d.p95, 95.0);
  EXPECT_DOUBLE_EQ(d.mean, 50.0);
}

TEST(Summary, FailuresCountedByReasonClass) {
  std::vector<EpisodeResult> runs(4);
  for (auto& r : runs) {
    r.obstacles = {{20.0, 20.0, 0, 0, 0}};
    r.destination_miss = 1.0;
  }
  runs[1].status = RunStatus::kFailed;
  runs[1].reason = "obstacle 1 at t=3.20s: spherical_ekf: range -3.5 m";
  runs[2].status = RunStatus::kFailed;
  runs[2].reason = "destination at t=9.00s: spherical_ekf: range -12 m";
  const StudySummary s = Summarize(runs);
  EXPECT_EQ(s.failed, 2);
  EXPECT_EQ(s.ok, 2);
  ASSERT_EQ(s.failure_reasons.size(), 1u);
  EXPECT_EQ(s.failure_reasons.begin()->second, 2);
  EXPECT_EQ(s.bands[0][0].successes, 2);  // failed runs are not successes
  EXPECT_EQ(s.bands[0][0].trials, 4);
}

}  // namespace
}  // namespace avoidlab
