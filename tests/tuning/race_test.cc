// Racing (tuning/race.h) on synthetic per-run losses whose paired tests can
// be done by hand, and its plan's refusals.

#include "avoidlab/tuning/race.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "avoidlab/config/config_io.h"
#include "avoidlab/tuning/tuning_plan.h"

namespace avoidlab {
namespace {

// Stages of 4, 8 and 12 runs at alpha 0.1: two looks at 0.05 each.
RacePlan Plan() {
  RacePlan plan;
  plan.stages = {4, 8, 12};
  plan.alpha = 0.1;
  return plan;
}

Incumbent Flat(double loss, int runs = 12) {
  return Incumbent{loss, std::vector<double>(runs, loss)};
}

// A candidate whose run i loses incumbent loss + d[i]; records the flights.
struct SyntheticCandidate {
  SyntheticCandidate(double base_loss, std::vector<double> differences)
      : base(base_loss), d(std::move(differences)) {}
  double base;
  std::vector<double> d;
  std::vector<std::pair<long long, long long>> flights;
  FlyRuns Fly() {
    return [this](long long first, long long count) {
      flights.emplace_back(first, count);
      std::vector<double> losses;
      for (long long i = first; i < first + count; ++i) {
        losses.push_back(base + d[static_cast<std::size_t>(i)]);
      }
      return losses;
    };
  }
};

TEST(Race, AConstantlyWorseCandidateStopsAfterTheFirstStage) {
  SyntheticCandidate worse{0.5, std::vector<double>(12, 0.1)};
  const RaceOutcome out = RunRace(Plan(), Flat(0.5), worse.Fly());
  ASSERT_EQ(out.looks.size(), 1u);
  EXPECT_TRUE(out.looks[0].stop);  // every difference 0.1: no doubt
  EXPECT_EQ(out.looks[0].test.p_greater, 0.0);
  EXPECT_EQ(out.losses.size(), 4u);
  EXPECT_EQ(worse.flights,
            (std::vector<std::pair<long long, long long>>{{0, 4}}));
  ASSERT_TRUE(out.stopped_value.has_value());
  EXPECT_DOUBLE_EQ(*out.stopped_value, 0.6);  // 0.5 + mean difference
}

TEST(Race, ANoisyWorseCandidateGoesOnUntilTheEvidenceIsEnough) {
  // After 4 runs: d = .04 -.02 .03 -.01, mean .01, sd sqrt(26e-4 / 3),
  // t = 0.679 with 3 dof, p = 0.27 > 0.05: go on. After 8 runs, with
  // .02 .03 .02 .03 more: mean .0175, sd sqrt(31.5e-4 / 7), t = 2.333
  // with 7 dof, p = 0.026 < 0.05: stop.
  SyntheticCandidate noisy{
      0.5, {0.04, -0.02, 0.03, -0.01, 0.02, 0.03, 0.02, 0.03, 9, 9, 9, 9}};
  const RaceOutcome out = RunRace(Plan(), Flat(0.5), noisy.Fly());
  ASSERT_EQ(out.looks.size(), 2u);
  EXPECT_FALSE(out.looks[0].stop);
  EXPECT_NEAR(out.looks[0].test.mean_difference, 0.01, 1e-15);
  EXPECT_NEAR(out.looks[0].test.t, 0.01 / std::sqrt(26e-4 / 3 / 4), 1e-9);
  EXPECT_NEAR(out.looks[0].test.p_greater, 0.2727, 1e-3);
  EXPECT_TRUE(out.looks[1].stop);
  EXPECT_NEAR(out.looks[1].test.mean_difference, 0.0175, 1e-15);
  EXPECT_NEAR(out.looks[1].test.t, 0.0175 / std::sqrt(31.5e-4 / 7 / 8), 1e-9);
  EXPECT_GT(out.looks[1].test.p_greater, 0.025);  // t(0.975, 7) = 2.365
  EXPECT_LT(out.looks[1].test.p_greater, 0.05);   // t(0.95, 7) = 1.895
  EXPECT_EQ(noisy.flights, (std::vector<std::pair<long long, long long>>{
                               {0, 4}, {4, 4}}));  // the 9s are never flown
  EXPECT_NEAR(*out.stopped_value, 0.5175, 1e-15);
}

TEST(Race, NeverStopsTheIncumbentOrABetterOrEquivocalCandidate) {
  const Incumbent incumbent = Flat(0.5);
  std::vector<double> alternating;
  for (int i = 0; i < 12; ++i) alternating.push_back(i % 2 ? -0.1 : 0.101);
  for (std::vector<double> d : {std::vector<double>(12, 0.0),
                                std::vector<double>(12, -0.1), alternating}) {
    SyntheticCandidate candidate{0.5, d};
    const RaceOutcome out = RunRace(Plan(), incumbent, candidate.Fly());
    EXPECT_FALSE(out.stopped_value.has_value());
    EXPECT_EQ(out.losses.size(), 12u);
    ASSERT_EQ(out.looks.size(), 2u);
    EXPECT_FALSE(out.looks[0].stop || out.looks[1].stop);
  }
}

TEST(Race, TheIncumbentIsTheBestRecordFlownOnEveryRun) {
  Incumbent incumbent;
  EvaluationRecord full;
  full.objective = 0.4;
  full.details["run_losses"] = std::vector<double>{0.3, 0.5};
  EvaluationRecord stopped;  // stopped early: no per-run losses
  stopped.objective = 0.1;
  EvaluationRecord worse = full;
  worse.objective = 0.45;
  EvaluationRecord better = full;
  better.objective = 0.2;
  better.details["run_losses"] = std::vector<double>{0.1, 0.3};
  EXPECT_TRUE(ConsiderForIncumbent(full, incumbent));
  EXPECT_FALSE(ConsiderForIncumbent(stopped, incumbent));
  EXPECT_FALSE(ConsiderForIncumbent(worse, incumbent));
  EXPECT_EQ(incumbent.objective, 0.4);
  EXPECT_TRUE(ConsiderForIncumbent(better, incumbent));
  EXPECT_EQ(incumbent.losses, (std::vector<double>{0.1, 0.3}));
}

TEST(Race, AStoppedCandidateCannotBeatTheIncumbent) {
  const Incumbent incumbent = Flat(0.5);
  SyntheticCandidate barely{0.5, std::vector<double>(12, 1e-9)};
  const RaceOutcome out = RunRace(Plan(), incumbent, barely.Fly());
  ASSERT_TRUE(out.stopped_value.has_value());
  EXPECT_GT(*out.stopped_value, incumbent.objective);
}

Status PlanWith(const std::string& toml) {
  Config c;
  if (Status s = ApplyTomlText(toml, "test", c); !s.ok()) return s;
  TuningPlan plan;
  return PlanTuning(c, plan);
}

TEST(Race, BadStagesAndAlphaAreRefusedNamingTheKey) {
  struct Case {
    const char* toml;
    const char* needle;
  };
  for (const Case& c : {
           Case{"[monte_carlo]\nruns = 1000\n[tuning]\nstages = [100, 50, "
                "1000]\n",
                "tuning.stages = [100, 50, 1000]: stages must increase"},
           Case{"[monte_carlo]\nruns = 1000\n[tuning]\nstages = [100, 300]\n",
                "the last stage must be the training run count "
                "monte_carlo.runs = 1000"},
           Case{"[monte_carlo]\nruns = 300\n[tuning]\nstages = [100, 300]\n"
                "objective = \"s1 + rmse_crlb\"\n",
                "rmse_crlb in tuning.objective are statistics of the whole "
                "batch"},
           Case{"[tuning]\nstages = [1, 1000]\n",
                "tuning.stages: expected an array of integers in [2, "},
           Case{"[tuning]\nstages = [\"100\"]\n",
                "tuning.stages: expected an array of integers"},
           Case{"[tuning]\nrace_alpha = 0.5\n", "tuning.race_alpha"},
           Case{"[tuning]\nrace_alpha = 0\n", "tuning.race_alpha"},
       }) {
    const Status s = PlanWith(c.toml);
    ASSERT_FALSE(s.ok()) << c.toml;
    EXPECT_NE(s.reason().find(c.needle), std::string::npos) << s.reason();
  }
  EXPECT_TRUE(
      PlanWith("[monte_carlo]\nruns = 300\n[tuning]\nstages = [100, 300]\n")
          .ok());
}

}  // namespace
}  // namespace avoidlab
