#include "avoidlab/tuning/objective.h"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace avoidlab
