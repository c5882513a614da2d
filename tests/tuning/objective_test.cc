#include "avoidlab/tuning/objective.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace avoidlab {
namespace {

EpisodeResult Outcome(double ratio, double miss,
                      RunStatus status = RunStatus::kOk) {
  EpisodeResult r;
  r.status = status;
  r.destination_miss = miss;
  ObstacleOutcome o;
  o.safety_radius = 20.0;
  o.closest_approach = ratio * 20.0;
  r.obstacles.push_back(o);
  return r;
}

TEST(Objective, ParsesWeightsAndNames) {
  Objective o;
  ASSERT_TRUE(Objective::Parse("3 s1 + s5+2*failure_rate + 0.5 surrogate", 1,
                               "tuning.objective", o)
                  .ok());
  ASSERT_EQ(o.terms().size(), 4u);
  EXPECT_EQ(o.terms()[0].weight, 3.0);
  EXPECT_EQ(o.terms()[1].name, "s5");
  EXPECT_EQ(o.terms()[1].weight, 1.0);
  EXPECT_EQ(o.terms()[2].weight, 2.0);
  EXPECT_EQ(o.Worst(), 6.5);
  EXPECT_EQ(o.ToString(), "3 s1 + 1 s5 + 2 failure_rate + 0.5 surrogate");
  Objective again;
  ASSERT_TRUE(Objective::Parse(o.ToString(), 1, "k", again).ok());
  EXPECT_EQ(again.ToString(), o.ToString());
}

TEST(Objective, RejectsBadExpressionsNamingTheKey) {
  for (const char* text : {"", "s6", "3 s1 +", "s1 s2", "0 s1", "-1 s1",
                           "s1 + s1", "s1_ob2", "banana"}) {
    Objective o;
    const Status s = Objective::Parse(text, 1, "tuning.objective", o);
    EXPECT_FALSE(s.ok()) << text;
    EXPECT_NE(s.reason().find("tuning.objective"), std::string::npos) << text;
    EXPECT_NE(s.reason().find("failure_rate"), std::string::npos)
        << "lists the terms: " << s.reason();
  }
  Objective two;
  EXPECT_TRUE(Objective::Parse("s1_ob2", 2, "k", two).ok());
}

TEST(Objective, TermsAreTheLossesOfTheirDefinition) {
  // 4 runs: in S-1; in S-3 only; too close (S-5 misses); failed.
  const std::vector<EpisodeResult> runs = {
      Outcome(1.05, 0.4), Outcome(0.75, 2.0), Outcome(0.3, 1.0),
      Outcome(1.0, 1.0, RunStatus::kFailed)};
  EXPECT_DOUBLE_EQ(TermLoss("s1", runs), 0.75);
  EXPECT_DOUBLE_EQ(TermLoss("s3", runs), 0.5);
  EXPECT_DOUBLE_EQ(TermLoss("s5", runs), 0.5);
  EXPECT_DOUBLE_EQ(TermLoss("s1_ob1", runs), 0.75);
  EXPECT_DOUBLE_EQ(TermLoss("failure_rate", runs), 0.25);
  EXPECT_DOUBLE_EQ(TermLoss("timeout_rate", runs), 0.0);
  // miss: min(M/10, 1) per run, failed runs 1.
  EXPECT_DOUBLE_EQ(TermLoss("miss", runs), (0.04 + 0.2 + 0.1 + 1.0) / 4.0);
  // A destination miss of 10 m or more is outside every band.
  EXPECT_DOUBLE_EQ(TermLoss("s5", {Outcome(1.0, 10.0)}), 1.0);
}

TEST(Objective, SurrogateIsZeroOnTheSphereOneAtContactAndMonotone) {
  EXPECT_DOUBLE_EQ(TermLoss("surrogate", {Outcome(1.0, 0.0)}), 0.0);
  // Touching the obstacle: closeness 1, miss 0 -> (1 + 0) / 2.
  EXPECT_DOUBLE_EQ(TermLoss("surrogate", {Outcome(0.0, 0.0)}), 0.5);
  EXPECT_DOUBLE_EQ(
      TermLoss("surrogate", {Outcome(1.0, 0.0, RunStatus::kFailed)}), 1.0);
  double last = -1.0;
  for (double ratio = 1.0; ratio >= 0.0; ratio -= 0.05) {
    const double v = TermLoss("surrogate", {Outcome(ratio, 0.0)});
    EXPECT_GT(v, last) << ratio;
    last = v;
  }
  // Smooth at the sphere: no kink (symmetric, zero slope).
  const double h = 1e-4;
  const double left = TermLoss("surrogate", {Outcome(1.0 - h, 0.0)});
  const double right = TermLoss("surrogate", {Outcome(1.0 + h, 0.0)});
  EXPECT_NEAR(left, right, 1e-15);
  EXPECT_LT(left, 1e-5);
}

TEST(Objective, ValueIsTheWeightedSum) {
  Objective o;
  ASSERT_TRUE(Objective::Parse("3 s1 + 2 failure_rate", 1, "k", o).ok());
  const std::vector<EpisodeResult> runs = {
      Outcome(1.0, 0.0), Outcome(1.0, 0.0, RunStatus::kFailed)};
  const ObjectiveValue v = o.Evaluate(runs);
  EXPECT_DOUBLE_EQ(v.value, 3 * 0.5 + 2 * 0.5);
  ASSERT_EQ(v.terms.size(), 2u);
  EXPECT_EQ(v.terms[0].first, "s1");
}

// A run of a synthetic estimator on one obstacle whose per-run error is
// `ratio` times the bound at both moments, with NEES coverage `coverage`.
EpisodeResult Estimated(double ratio, double coverage = 0.9) {
  EpisodeResult r = Outcome(2.0, 1.0);
  r.has_metrics = true;
  r.tracks.resize(2);
  TrackMetrics& m = r.tracks[0].metrics;
  m.crlb_tgo5 = 4.0;
  m.error_tgo5 = ratio * 4.0;
  m.crlb_closest = 0.5;
  m.error_closest = ratio * 0.5;
  m.nees_coverage = coverage;
  return r;
}

// 95 runs at 0.8x the bound and 5 planted lost runs at 1000x: the ratio
// and outlier terms see exactly the 5 (each scores 1, the others 0), while
// RMSE / sqrt CRLB is set by them alone.
TEST(Objective, EstimationTermsCountPlantedOutlierRuns) {
  std::vector<EpisodeResult> runs;
  for (int i = 0; i < 100; ++i) runs.push_back(Estimated(i % 20 ? 0.8 : 1e3));
  EXPECT_DOUBLE_EQ(TermLoss("crlb_outliers", runs), 0.05);
  EXPECT_DOUBLE_EQ(TermLoss("crlb_ratio", runs), 0.05);
  // RMSE = 4 sqrt((95 * 0.64 + 5e6) / 100), sqrt CRLB = 4.
  const double rmse_over_bound = std::sqrt((95 * 0.64 + 5e6) / 100.0);
  EXPECT_NEAR(TermLoss("rmse_crlb", runs), 1.0 - 1.0 / rmse_over_bound, 1e-12);
  EXPECT_NEAR(TermLoss("nees_coverage", runs), 0.1, 1e-12);
  // A ratio of 5.5 scores (5.5 - 1) / 9 = 0.5; a failed run without
  // metrics scores 1 on every per-run estimation term.
  EXPECT_DOUBLE_EQ(TermLoss("crlb_ratio", {Estimated(5.5)}), 0.5);
  const EpisodeResult failed = Outcome(2.0, 1.0, RunStatus::kFailed);
  for (const char* term : {"crlb_ratio", "crlb_outliers", "nees_coverage"}) {
    EXPECT_EQ(TermLoss(term, {failed}), 1.0) << term;
  }
  Objective o;
  ASSERT_TRUE(
      Objective::Parse("s1 + crlb_outliers + anees_band + rmse_crlb", 1, "k", o)
          .ok());
  EXPECT_TRUE(o.NeedsMetrics());
  EXPECT_EQ(o.BatchTerms(), "anees_band, rmse_crlb");
  ASSERT_TRUE(Objective::Parse("s1 + surrogate", 1, "k", o).ok());
  EXPECT_FALSE(o.NeedsMetrics());
  EXPECT_EQ(o.BatchTerms(), "");
}

// anees_band: per step the ANEES over the runs against its 95 % band. Two
// steps (t = 1, 2) of 50 runs: NEES 3 everywhere is inside at both steps;
// NEES 30 at t = 2 puts that step outside: loss 1/2.
TEST(Objective, AneesBandCountsStepsOutsideTheBand) {
  auto with_series = [](double second_nees) {
    EpisodeResult r = Estimated(0.8);
    r.series = std::make_shared<RunSeries>();
    r.series->samples.resize(2);
    for (double t : {1.0, 2.0}) {
      TrackSample s;
      s.t = t;
      s.closed_loop = true;
      s.nees_inertial = t == 1.0 ? 3.0 : second_nees;
      r.series->samples[0].push_back(s);
    }
    return r;
  };
  std::vector<EpisodeResult> good(50, with_series(3.0));
  EXPECT_DOUBLE_EQ(TermLoss("anees_band", good), 0.0);
  std::vector<EpisodeResult> bad(50, with_series(30.0));
  EXPECT_DOUBLE_EQ(TermLoss("anees_band", bad), 0.5);
}

}  // namespace
}  // namespace avoidlab
