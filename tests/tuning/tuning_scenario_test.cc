// Scenario families: a candidate's objective on two scenarios is the
// weighted sum of its objectives on each alone; the refusals name the key;
// a study validates every scenario, transfer ones included.

#include "avoidlab/tuning/tuning_scenario.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "avoidlab/tuning/candidate.h"
#include "avoidlab/tuning/tuning_plan.h"
#include "avoidlab/tuning/tuning_study.h"
#include "tests/tuning/test_support.h"

namespace avoidlab {
namespace {

using testing::ReadFile;

class TuningScenarioTest : public ::testing::Test {
 protected:
  void SetUp() override { root_ = testing::FreshDirectory("scenarios"); }
  void TearDown() override { std::filesystem::remove_all(root_); }

  std::string Overlay(const std::string& name, const std::string& toml) {
    const std::filesystem::path path = root_ / (name + ".toml");
    std::ofstream(path) << toml;
    return path.string();
  }

  // One obstacle with DGG (the config's own scenario, written out) and two
  // obstacles with NGG; fast RK4 flights.
  Config TwoScenarios() {
    Config c;
    c.estimator.propagator = PropagatorKind::kRk4;
    c.sim.dt = 0.05;
    c.camera.rate_hz = 20;
    c.monte_carlo.runs = 8;
    c.tuning.validation_runs = 6;
    c.tuning.validation_seed = 99;
    c.tuning.scenarios = {
        Overlay("one", "[scenario]\nobstacles = 1\n"),
        Overlay("two",
                "[scenario]\nobstacles = 2\n[guidance]\nlaw = \"ngg\"\n")};
    c.tuning.scenario_weights = {2.0, 0.5};
    return c;
  }

  // The refusal of PlanTuning for `config`.
  static std::string Refusal(const Config& config) {
    TuningPlan plan;
    const Status s = PlanTuning(config, plan);
    EXPECT_FALSE(s.ok());
    return s.reason();
  }

  std::filesystem::path root_;
};

TEST_F(TuningScenarioTest, TwoScenarioObjectiveIsTheWeightedSumOfEach) {
  TuningPlan plan;
  ASSERT_TRUE(PlanTuning(TwoScenarios(), plan).ok());
  ASSERT_EQ(plan.scenarios.size(), 2u);
  EXPECT_TRUE(plan.family());
  EXPECT_EQ(plan.scenarios[0].name, "one");
  EXPECT_EQ(plan.scenarios[1].config.scenario.obstacles, 2);
  std::vector<double> x = plan.space.StartPhysical();
  x[1] = x[2] = 1e-3;  // a candidate, not the start
  const CandidateRuns runs{5, 8, 2};
  CandidateRuns with_losses = runs;
  with_losses.keep_losses = true;
  std::vector<CandidateScenario> both, one, two;
  for (const TuningScenario& s : plan.scenarios) {
    both.push_back({&s.config, &s.objective, s.weight, s.name});
  }
  one.push_back(
      {&plan.scenarios[0].config, &plan.scenarios[0].objective, 1.0, ""});
  two.push_back(
      {&plan.scenarios[1].config, &plan.scenarios[1].objective, 1.0, ""});
  const Evaluation e = EvaluateCandidate(plan, both, x, with_losses);
  const Evaluation a = EvaluateCandidate(plan, one, x, with_losses);
  const Evaluation b = EvaluateCandidate(plan, two, x, with_losses);
  // The two scenarios fly different worlds: different objectives.
  EXPECT_NE(a.objective, b.objective);
  EXPECT_DOUBLE_EQ(e.objective, 2.0 * a.objective + 0.5 * b.objective);
  ASSERT_EQ(e.terms.size(), a.terms.size());
  for (std::size_t j = 0; j < e.terms.size(); ++j) {
    EXPECT_EQ(e.terms[j].first, a.terms[j].first);
    EXPECT_DOUBLE_EQ(e.terms[j].second,
                     2.0 * a.terms[j].second + 0.5 * b.terms[j].second);
  }
  // Run i's loss is the weighted sum of run i's losses, and their mean is
  // the objective (racing pairs these).
  const auto la = a.details["run_losses"].get<std::vector<double>>();
  const auto lb = b.details["run_losses"].get<std::vector<double>>();
  const auto le = e.details["run_losses"].get<std::vector<double>>();
  ASSERT_EQ(le.size(), 8u);
  double mean = 0.0;
  for (std::size_t i = 0; i < le.size(); ++i) {
    EXPECT_DOUBLE_EQ(le[i], 2.0 * la[i] + 0.5 * lb[i]);
    mean += le[i] / 8.0;
  }
  EXPECT_NEAR(mean, e.objective, 1e-12);
  // Each scenario's own details, and the runs flown in each.
  EXPECT_EQ(e.details["runs"], 8);
  EXPECT_EQ(e.details["scenarios"]["two"]["objective"].get<double>(),
            b.objective);
  EXPECT_EQ(e.details["scenarios"]["one"]["band_successes"],
            a.details["band_successes"]);
}

TEST_F(TuningScenarioTest, WithoutScenariosTheConfigIsTheOneUnnamedScenario) {
  Config c = TwoScenarios();
  c.tuning.scenarios.clear();
  c.tuning.scenario_weights.clear();
  TuningPlan plan;
  ASSERT_TRUE(PlanTuning(c, plan).ok());
  ASSERT_EQ(plan.scenarios.size(), 1u);
  EXPECT_FALSE(plan.family());
  // Flown as a list of one, it is the single-config evaluation bit for bit.
  const std::vector<double> x = plan.space.StartPhysical();
  const Evaluation alone = EvaluateCandidate(plan, plan.config, x, {5, 6, 2});
  const Evaluation listed = EvaluateCandidate(
      plan,
      {{&plan.scenarios[0].config, &plan.scenarios[0].objective, 1.0, ""}}, x,
      {5, 6, 2});
  EXPECT_EQ(alone.objective, listed.objective);
  EXPECT_EQ(alone.terms, listed.terms);
  EXPECT_EQ(alone.details.dump(), listed.details.dump());
}

TEST_F(TuningScenarioTest, RefusalsNameTheKey) {
  Config c = TwoScenarios();
  c.tuning.scenario_weights = {1.0};
  EXPECT_NE(Refusal(c).find("tuning.scenario_weights: 1 weight(s) for 2"),
            std::string::npos);

  c = TwoScenarios();
  c.tuning.scenarios.push_back(Overlay("runs", "[monte_carlo]\nruns = 3\n"));
  c.tuning.scenario_weights.push_back(1.0);
  EXPECT_NE(Refusal(c).find("tuning.scenarios[2]: changes monte_carlo.runs "
                            "(from 8 to 3)"),
            std::string::npos)
      << Refusal(c);

  c = TwoScenarios();
  c.tuning.scenarios[1] =
      Overlay("filter", "[estimator]\nobstacles = \"cartesian_ekf\"\n");
  EXPECT_NE(Refusal(c).find("tuning.scenarios[1]: changes estimator.obstacles"),
            std::string::npos);
  EXPECT_NE(Refusal(c).find("the estimator under test"), std::string::npos);

  c = TwoScenarios();
  c.tuning.transfer = {c.tuning.scenarios[1]};
  EXPECT_NE(Refusal(c).find("tuning.transfer[0]: "), std::string::npos);
  EXPECT_NE(Refusal(c).find("is tuning.scenarios[1] already; a transfer "
                            "scenario is held out"),
            std::string::npos)
      << Refusal(c);

  c = TwoScenarios();
  c.tuning.scenarios[1] = (root_ / "missing.toml").string();
  EXPECT_EQ(Refusal(c).rfind("tuning.scenarios[1]: ", 0), 0u) << Refusal(c);

  c = TwoScenarios();
  c.scenario.obstacles = 2;
  c.tuning.objective = "s1_ob2";  // scenario "one" has one obstacle
  EXPECT_NE(Refusal(c).find("tuning.scenarios[0]: tuning.objective"),
            std::string::npos)
      << Refusal(c);
}

TEST_F(TuningScenarioTest, AStudyValidatesEveryScenarioAndTheTransferOnes) {
  Config c = TwoScenarios();
  c.monte_carlo.runs = 4;
  c.tuning.max_evaluations = 3;
  c.tuning.transfer = {Overlay("held_out",
                               "[scenario]\nobstacles = 2\n[guidance]\n"
                               "law = \"dgg\"\n")};
  TuneRequest request;
  ASSERT_TRUE(PlanTuning(c, request.plan).ok());
  request.out_dir = root_ / "study";
  request.clock = testing::FakeClock(0.25);
  TuningStudy study(std::move(request));
  bool bad_input = false;
  ASSERT_TRUE(study.Prepare(bad_input).ok());
  TuneOutcome outcome;
  ASSERT_TRUE(study.Run(outcome).ok());
  for (const char* name : {"one", "two", "held_out"}) {
    for (const char* side : {"untuned", "tuned"}) {
      EXPECT_TRUE(std::filesystem::exists(root_ / "study" / "validation" /
                                          name / side / "runs.csv"))
          << name << "/" << side;
    }
  }
  const nlohmann::json summary =
      nlohmann::json::parse(ReadFile(root_ / "study" / "summary.json"));
  ASSERT_EQ(summary["scenarios"].size(), 3u);
  EXPECT_EQ(summary["scenarios"][2]["name"], "held_out");
  EXPECT_EQ(summary["scenarios"][2]["transfer"], true);
  // The combined validation objective is the weighted sum over the
  // training scenarios only.
  const auto objective = [&](int i, const char* side) {
    return summary["scenarios"][i]["validation"][side]["objective"]
        .get<double>();
  };
  EXPECT_DOUBLE_EQ(
      summary["objective_values"]["validation"]["tuned"].get<double>(),
      2.0 * objective(0, "tuned") + 0.5 * objective(1, "tuned"));
  // Training episodes count both scenarios: (baseline + the search
  // evaluations that flew) x 4 runs x 2 scenarios.
  EXPECT_EQ(summary["training_episodes"]["flown"].get<long long>() % 8, 0);
  EXPECT_NE(outcome.report.find("held_out (transfer)"), std::string::npos);
  EXPECT_NE(outcome.report.find("training scenarios (weighted sum)"),
            std::string::npos);
}

TEST_F(TuningScenarioTest,
       AFamilyResumesToTheSameJournalAndRefusesAChangedOverlay) {
  Config c = TwoScenarios();
  c.monte_carlo.runs = 4;
  c.tuning.max_evaluations = 5;
  c.tuning.stages = {2, 4};  // raced, so the incumbent is rebuilt on resume
  c.tuning.race_alpha = 0.45;
  auto study = [&](const std::string& dir, bool resume,
                   TuneCallbacks callbacks) {
    TuneRequest request;
    EXPECT_TRUE(PlanTuning(c, request.plan).ok());
    request.out_dir = root_ / dir;
    request.resume = resume;
    request.callbacks = std::move(callbacks);
    request.clock = testing::FakeClock(0.25);
    TuningStudy s(std::move(request));
    bool bad_input = false;
    if (Status st = s.Prepare(bad_input); !st.ok()) return st;
    TuneOutcome outcome;
    return s.Run(outcome);
  };
  ASSERT_TRUE(study("a", false, {}).ok());
  TuneCallbacks dies;
  dies.on_evaluation = [](const EvaluationRecord& r, const SearchProgress&) {
    if (r.index == 2) throw std::runtime_error("killed");
  };
  EXPECT_FALSE(study("b", false, dies).ok());
  ASSERT_TRUE(study("b", true, {}).ok());
  EXPECT_EQ(testing::JournalWithoutTiming(root_ / "b" / "journal.jsonl"),
            testing::JournalWithoutTiming(root_ / "a" / "journal.jsonl"));
  EXPECT_EQ(ReadFile(root_ / "b" / "tuned.toml"),
            ReadFile(root_ / "a" / "tuned.toml"));
  // The same path with other contents is another study.
  std::ofstream(c.tuning.scenarios[1])
      << "[scenario]\nobstacles = 2\n[guidance]\nlaw = \"dgg\"\n";
  const Status refused = study("b", true, {});
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.reason().find("the journal's scenarios differ"),
            std::string::npos)
      << refused.reason();
}

}  // namespace
}  // namespace avoidlab
