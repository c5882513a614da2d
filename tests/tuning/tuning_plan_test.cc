#include "avoidlab/tuning/tuning_plan.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "avoidlab/config/config_io.h"

namespace avoidlab {
namespace {

TEST(TuningPlan, TheDefaultConfigPlansTheSphericalEkfSearch) {
  TuningPlan plan;
  const Status s = PlanTuning(Config{}, plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(plan.space.size(), 9);
  EXPECT_EQ(plan.search.kind, AlgorithmKind::kLocal);
  EXPECT_EQ(plan.objective.ToString(),
            "3 s1 + 1 s2 + 1 s3 + 1 s4 + 1 s5 + 2 "
            "failure_rate + 1 surrogate");
}

TEST(TuningPlan, SearchSettingsChangeOnlyTheSearchConfig) {
  Config c;
  c.tuning.search_settings = {"estimator.propagator=rk4",
                              "estimator.rk4_substeps=2"};
  TuningPlan plan;
  ASSERT_TRUE(PlanTuning(c, plan).ok());
  EXPECT_EQ(plan.search_config.estimator.propagator, PropagatorKind::kRk4);
  EXPECT_EQ(plan.search_config.estimator.rk4_substeps, 2);
  EXPECT_EQ(plan.config.estimator.propagator, PropagatorKind::kCvode);
}

struct BadPlan {
  const char* name;
  std::vector<std::string> settings;
  const char* needle;
};

class TuningPlanErrors : public ::testing::TestWithParam<BadPlan> {};

TEST_P(TuningPlanErrors, NameTheKey) {
  Config c;
  for (const std::string& s : GetParam().settings) {
    const Status applied = ApplySetting(s, c);
    ASSERT_TRUE(applied.ok()) << applied.reason();
  }
  TuningPlan plan;
  const Status s = PlanTuning(c, plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find(GetParam().needle), std::string::npos)
      << s.reason();
}

INSTANTIATE_TEST_SUITE_P(
    All, TuningPlanErrors,
    ::testing::Values(
        BadPlan{"UnknownParameter",
                {R"(tuning.parameters=["estimator.q"])"},
                "tuning.parameters: unknown key 'estimator.q'"},
        BadPlan{"UnknownAlgorithm",
                {"tuning.algorithm=LN_FOO"},
                "tuning.algorithm: unknown algorithm \"LN_FOO\""},
        BadPlan{"MultiLevelWithoutLocal",
                {"tuning.algorithm=G_MLSL_LDS"},
                "tuning.local_algorithm"},
        BadPlan{"GlobalWithoutFiniteBounds",
                {"tuning.algorithm=GN_DIRECT_L",
                 "tuning.bounds.estimator.q_range.hi=inf"},
                "global algorithms need finite bounds"},
        BadPlan{"StartsWithGlobal",
                {"tuning.algorithm=GN_CRS2_LM", "tuning.starts=3"},
                "tuning.starts = 3"},
        BadPlan{"UnknownTerm",
                {"tuning.objective=\"3 s1 + ace\""},
                "unknown term 'ace'"},
        BadPlan{"ValidationOverlapsTraining",
                {"tuning.validation_seed=1"},
                "tuning.validation_seed = 1 equals monte_carlo.seed"},
        BadPlan{"SearchSettingOfASearchedKey",
                {R"(tuning.search_settings=["estimator.a1=2"])"},
                "sets estimator.a1, which is searched"},
        BadPlan{"SearchSettingUnknown",
                {R"(tuning.search_settings=["estimator.propagatr=rk4"])"},
                "tuning.search_settings: \"estimator.propagatr=rk4\": "
                "unknown key 'estimator.propagatr'"},
        BadPlan{"SearchSettingOfTheRuns",
                {R"(tuning.search_settings=["monte_carlo.runs=10"])"},
                "monte_carlo.* and tuning.*"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(TuningPlan, ZeroBudgetIsOutOfRange) {
  Config c;
  const Status s = ApplySetting("tuning.max_evaluations=0", c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("tuning.max_evaluations: value 0 is out of range"),
            std::string::npos)
      << s.reason();
}

}  // namespace
}  // namespace avoidlab

namespace avoidlab {
namespace {

// The shipped studies load and plan (every key valid, the space non-empty).
TEST(TuningPlan, ShippedStudiesArePlannable) {
  const std::filesystem::path dir =
      std::filesystem::path(AVOIDLAB_SOURCE_DIR) / "experiments" / "studies";
  // Scenario overlays are relative to the working directory: the studies
  // are run from the repository's root.
  const std::filesystem::path was = std::filesystem::current_path();
  std::filesystem::current_path(AVOIDLAB_SOURCE_DIR);
  int studies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    Config c;
    const Status loaded = ApplyTomlFile(entry.path().string(), c);
    ASSERT_TRUE(loaded.ok()) << loaded.reason();
    // Comparison studies (`avoidlab compare`: they have variants) are
    // tested with their plans.
    if (!c.compare.variants.empty()) continue;
    ASSERT_TRUE(c.Validate().ok()) << entry.path();
    TuningPlan plan;
    const Status planned = PlanTuning(c, plan);
    EXPECT_TRUE(planned.ok()) << entry.path() << ": " << planned.reason();
    EXPECT_GE(plan.space.size(), 7) << entry.path();
    ++studies;
  }
  std::filesystem::current_path(was);
  EXPECT_GE(studies, 3);
}

}  // namespace
}  // namespace avoidlab
