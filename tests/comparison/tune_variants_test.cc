// Tune, then compare: the refusals name the key before anything runs; the
// tuned variants' comparison flies exactly the point each study chose, and
// its bands are that study's tuned validation (the same runs); a second
// run resumes the journals to the same point.

#include "avoidlab/comparison/tune_variants.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "avoidlab/comparison/compare_study.h"
#include "avoidlab/record/success_bands.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

class TuneVariantsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("avoidlab_tune_variants_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A fast two-variant comparison (RK4, 0.05 s steps), tuned with 3
  // evaluations of 6 runs, compared on 8 runs; `extra` is appended.
  Status Load(const std::string& extra, ComparePlan& plan) {
    const fs::path path = dir_ / "plan.toml";
    std::ofstream(path) << R"(
[monte_carlo]
runs = 8
seed = 1
threads = 2
[sim]
dt = 0.05
[camera]
rate_hz = 20
[estimator]
propagator = "rk4"
[tuning]
max_evaluations = 3
[compare]
baseline = "spherical"
tune_each = true
tune_runs = 6
tune_seed = 7
)" + extra + R"(
[[compare.variant]]
name = "spherical"
[[compare.variant]]
name = "cartesian"
set = { "estimator.obstacles" = "cartesian_ekf" }
)";
    return LoadComparePlan(path.string(), nullptr, plan);
  }

  // PlanVariantTunings' refusal of the plan after `change`.
  std::string Refusal(const std::function<void(ComparePlan&)>& change) {
    ComparePlan plan;
    const Status loaded = Load("", plan);
    if (!loaded.ok()) return loaded.reason();
    change(plan);
    std::vector<VariantTuning> tunings;
    const Status s = PlanVariantTunings(plan, tunings);
    EXPECT_FALSE(s.ok());
    return s.reason();
  }

  fs::path dir_;
};

TEST_F(TuneVariantsTest, RefusalsNameTheKeyBeforeAnythingRuns) {
  EXPECT_NE(Refusal([](ComparePlan& p) {
              p.base.compare.tune_seed = 1;
            }).find("compare.tune_seed = 1 equals monte_carlo.seed"),
            std::string::npos);
  // A variant whose estimator has none of the parameters asked for.
  const std::string none = Refusal([](ComparePlan& p) {
    p.variants[1].config.tuning.parameters = {
        "estimator.particle_filter.resample_ess"};
  });
  EXPECT_NE(none.find("compare.tune_each: compare.variant[1] (\"cartesian\"): "
                      "tuning.parameters"),
            std::string::npos)
      << none;
  EXPECT_NE(none.find("give this variant tunable parameters"),
            std::string::npos);
  // A variant may not tune with another algorithm or budget.
  const std::string budget = Refusal(
      [](ComparePlan& p) { p.variants[0].config.tuning.max_evaluations = 9; });
  EXPECT_NE(budget.find("compare.variant[0] (\"spherical\"): changes "
                        "tuning.max_evaluations (from 3 to 9)"),
            std::string::npos)
      << budget;
}

TEST_F(TuneVariantsTest, TheComparisonFliesTheTunedPointsOnTheValidationRuns) {
  ComparePlan plan;
  ASSERT_TRUE(Load("", plan).ok());
  std::vector<VariantTuning> tunings;
  ASSERT_TRUE(PlanVariantTunings(plan, tunings).ok());
  ASSERT_EQ(tunings.size(), 2u);
  // Training on (tune_seed, tune_runs); validation on the comparison's runs.
  EXPECT_EQ(tunings[1].plan.config.monte_carlo.seed, 7);
  EXPECT_EQ(tunings[1].plan.config.monte_carlo.runs, 6);
  EXPECT_EQ(tunings[1].plan.config.tuning.validation_seed, 1);
  EXPECT_EQ(tunings[1].plan.config.tuning.validation_runs, 8);
  const Config untuned = plan.variants[1].config;
  bool interrupted = true;
  ASSERT_TRUE(
      TuneVariants(dir_ / "tuning", tunings, plan, {true, {}}, interrupted)
          .ok());
  EXPECT_FALSE(interrupted);
  // The tuned point is in the variant's config.
  Config expected = untuned;
  ASSERT_TRUE(tunings[1].plan.space.Apply(tunings[1].tuned, expected).ok());
  EXPECT_EQ(expected.estimator.q_azimuth,
            plan.variants[1].config.estimator.q_azimuth);

  const CompareOutcome outcome = RunComparison(plan, {2, true, {}});
  ASSERT_FALSE(outcome.interrupted);
  for (std::size_t v = 0; v < 2; ++v) {
    const nlohmann::json& bands =
        tunings[v].summary["validation"]["tuned"]["bands_all_obstacles"];
    for (int b = 1; b <= kBandCount; ++b) {
      const std::vector<bool> hits =
          BandIndicators(outcome.variants[v].results, b, -1);
      const long long k = std::count(hits.begin(), hits.end(), true);
      const std::string band = "S-" + std::to_string(b);
      EXPECT_EQ(k, bands[band]["successes"].get<long long>())
          << tunings[v].name << " S-" << b;
    }
  }
  // Run again: the journals are resumed to the same points.
  ComparePlan again;
  ASSERT_TRUE(Load("", again).ok());
  std::vector<VariantTuning> resumed;
  ASSERT_TRUE(PlanVariantTunings(again, resumed).ok());
  ASSERT_TRUE(
      TuneVariants(dir_ / "tuning", resumed, again, {true, {}}, interrupted)
          .ok());
  for (std::size_t v = 0; v < 2; ++v) {
    EXPECT_EQ(resumed[v].tuned, tunings[v].tuned);
    EXPECT_EQ(resumed[v].summary["evaluations_replayed"], 3);
  }
  // The report's section names both variants and pairs them.
  CompareOutcome with_tuning = outcome;
  with_tuning.tuning = {{"spherical", "", tunings[0].summary},
                        {"cartesian", "", tunings[1].summary}};
  const std::string md = TunedVariantsMarkdown(plan, with_tuning);
  EXPECT_NE(md.find("## Tuning (compare.tune_each)"), std::string::npos);
  EXPECT_NE(md.find("| `cartesian` | `estimator.cartesian.q_position` |"),
            std::string::npos);
  EXPECT_NE(md.find("| `spherical` | `cartesian` | "), std::string::npos);
}

}  // namespace
}  // namespace avoidlab
