#include "avoidlab/tuning/candidate.h"

#include <gtest/gtest.h>

namespace avoidlab {
namespace {

// A small, fast study: RK4 propagation, 24 runs.
TuningPlan SmallPlan() {
  Config c;
  c.estimator.propagator = PropagatorKind::kRk4;
  TuningPlan plan;
  EXPECT_TRUE(PlanTuning(c, plan).ok());
  return plan;
}

TEST(Candidate, ObjectiveIsBitIdenticalOnOneAndTwoThreads) {
  const TuningPlan plan = SmallPlan();
  std::vector<double> x = plan.space.StartPhysical();
  x[1] = x[2] = 1e-3;  // q_azimuth, q_elevation: a candidate, not the start
  const Evaluation one = EvaluateCandidate(plan, plan.config, x, {7, 24, 1});
  const Evaluation two = EvaluateCandidate(plan, plan.config, x, {7, 24, 2});
  EXPECT_EQ(one.objective, two.objective);
  EXPECT_EQ(one.terms, two.terms);
  EXPECT_EQ(one.details.dump(), two.details.dump());
  // And it is a function of the point: another point, another value.
  const Evaluation start = EvaluateCandidate(
      plan, plan.config, plan.space.StartPhysical(), {7, 24, 2});
  EXPECT_NE(start.objective, one.objective);
}

TEST(Candidate, KeepsPerRunFlagsForThePairedTest) {
  const TuningPlan plan = SmallPlan();
  const Evaluation e = EvaluateCandidate(
      plan, plan.config, plan.space.StartPhysical(), {3, 12, 0, true});
  const std::string flags = e.details["success_flags"]["S-5"];
  EXPECT_EQ(flags.size(), 12u);
  long long ones = 0;
  for (char c : flags) ones += c == '1';
  EXPECT_EQ(ones, e.details["band_successes"]["all"][4].get<long long>());
  EXPECT_EQ(e.details["runs"], 12);
}

TEST(Candidate, AnInvalidPointScoresTheWorstValueWithItsReason) {
  TuningPlan plan = SmallPlan();
  // A point outside the field's allowed range (only possible by hand).
  std::vector<double> x = plan.space.StartPhysical();
  x[8] = 1.5;  // estimator.delta
  const Evaluation e = EvaluateCandidate(plan, plan.config, x, {1, 5, 1});
  EXPECT_EQ(e.objective, plan.objective.Worst());
  EXPECT_NE(e.details["invalid"].get<std::string>().find("estimator.delta"),
            std::string::npos);
}

}  // namespace
}  // namespace avoidlab
