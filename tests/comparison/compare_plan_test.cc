#include "avoidlab/comparison/compare_plan.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <vector>

#include "avoidlab/comparison/tune_variants.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test for the plan and its overlays.
class ComparePlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string id = std::string(info->test_suite_name()) + "_" + info->name();
    for (char& c : id) {
      if (c == '/') c = '_';
    }
    dir_ = fs::temp_directory_path() / ("avoidlab_compare_plan_" + id);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }

  Status Load(const std::string& text, ComparePlan& plan,
              const std::function<Status(Config&)>& customize = nullptr) {
    return LoadComparePlan(Write("plan.toml", text), customize, plan);
  }

  fs::path dir_;
};

constexpr const char* kTwoVariants = R"(
[compare]
baseline = "a"

[[compare.variant]]
name = "a"

[[compare.variant]]
name = "b"
set = { "guidance.law" = "ngg" }
)";

TEST_F(ComparePlanTest, LoadsVariantsInOrderWithTheirSettings) {
  Write("overlays/tuned.toml", "[estimator]\nq_azimuth = 0.01\n");
  ComparePlan plan;
  const Status s = Load(R"(
[guidance]
n_g = 6.0

[monte_carlo]
runs = 50
seed = 3

[compare]
baseline = "spherical_dgg"

[[compare.variant]]
name = "cartesian-ngg"
set = { "guidance.law" = "ngg", "estimator.obstacles" = "cartesian_ekf", "estimator.q_range" = 0.5 }

[[compare.variant]]
name = "spherical_dgg"
description = """
the paper's filter
and law"""
overlays = ["overlays/tuned.toml"]

[camera]
m0 = 15.0
)",
                        plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(plan.source, (dir_ / "plan.toml").string());
  EXPECT_EQ(plan.mode, CompareMode::kClosedLoop);
  EXPECT_EQ(plan.baseline, "spherical_dgg");
  EXPECT_EQ(plan.baseline_index, 1);
  // The two written, then the perfect-information reference: the baseline
  // on the truth (compare.perfect_information, on by default).
  ASSERT_EQ(plan.variants.size(), 3u);
  EXPECT_EQ(plan.reference_index, 2);
  const CompareVariant& reference = plan.variants[2];
  EXPECT_EQ(reference.name, "perfect_information");
  EXPECT_EQ(reference.config.sim.belief, BeliefSource::kTruth);
  EXPECT_EQ(reference.config.guidance.law, GuidanceLawKind::kDgg);
  EXPECT_EQ(reference.overlays, plan.variants[1].overlays);
  EXPECT_EQ(reference.sets.back(), "sim.belief=truth");
  const CompareVariant& a = plan.variants[0];
  const CompareVariant& b = plan.variants[1];
  EXPECT_EQ(a.name, "cartesian-ngg");
  EXPECT_EQ(b.name, "spherical_dgg");
  EXPECT_EQ(a.description, "");
  EXPECT_EQ(b.description, "the paper's filter\nand law");

  EXPECT_EQ(a.config.guidance.law, GuidanceLawKind::kNgg);
  EXPECT_EQ(b.config.guidance.law, GuidanceLawKind::kDgg);
  EXPECT_EQ(a.config.estimator.obstacles, "cartesian_ekf");
  EXPECT_EQ(b.config.estimator.obstacles, "spherical_ekf");
  EXPECT_DOUBLE_EQ(a.config.estimator.q_range, 0.5);
  EXPECT_DOUBLE_EQ(b.config.estimator.q_range, Config{}.estimator.q_range);
  EXPECT_DOUBLE_EQ(b.config.estimator.q_azimuth, 0.01);
  EXPECT_DOUBLE_EQ(a.config.estimator.q_azimuth, Config{}.estimator.q_azimuth);
  EXPECT_TRUE(a.overlays.empty());
  ASSERT_EQ(b.overlays.size(), 1u);
  EXPECT_EQ(b.overlays[0], (dir_ / "overlays" / "tuned.toml").string());
  ASSERT_EQ(a.sets.size(), 3u);
  EXPECT_EQ(a.sets[0], "guidance.law=\"ngg\"");
  EXPECT_EQ(a.sets[1], "estimator.obstacles=\"cartesian_ekf\"");
  EXPECT_EQ(a.sets[2], "estimator.q_range=0.5");
  EXPECT_TRUE(b.sets.empty());

  // Base keys before and after [compare] reach the base and every variant.
  for (const Config* c :
       std::initializer_list<const Config*>{&plan.base, &a.config, &b.config}) {
    EXPECT_DOUBLE_EQ(c->guidance.n_g, 6.0);
    EXPECT_DOUBLE_EQ(c->camera.m0, 15.0);
    EXPECT_EQ(c->monte_carlo.runs, 50);
    EXPECT_EQ(c->monte_carlo.seed, 3);
    EXPECT_EQ(c->sim.belief, BeliefSource::kEstimated);
  }
  EXPECT_EQ(plan.base.guidance.law, GuidanceLawKind::kDgg);
  EXPECT_FALSE(plan.sequential.enabled);
  EXPECT_EQ(plan.sequential.batch, 250);
}

TEST_F(ComparePlanTest, OverlaysApplyInOrderThenSets) {
  Write("one.toml", "[estimator]\nq_range = 1.0\nq_azimuth = 0.5\n");
  const std::string absolute =
      Write("sub/two.toml", "[estimator]\nq_azimuth = 0.25\n");
  ComparePlan plan;
  const Status s = Load(R"(
[compare]
baseline = "x"
[[compare.variant]]
name = "x"
overlays = ["one.toml", ")" +
                            absolute + R"("]
set = { "guidance.n_g" = 5, "estimator.q_range" = 2.0, "monte_carlo.seed" = 1 }
)",
                        plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  const CompareVariant& x = plan.variants[0];
  EXPECT_DOUBLE_EQ(x.config.estimator.q_range, 2.0);     // set beats overlay
  EXPECT_DOUBLE_EQ(x.config.estimator.q_azimuth, 0.25);  // later overlay
  EXPECT_DOUBLE_EQ(x.config.guidance.n_g, 5.0);
  ASSERT_EQ(x.overlays.size(), 2u);
  EXPECT_EQ(x.overlays[0], (dir_ / "one.toml").string());
  EXPECT_EQ(x.overlays[1], absolute);
  // Written order, floats kept floats; the seed is set to its own value.
  ASSERT_EQ(x.sets.size(), 3u);
  EXPECT_EQ(x.sets[0], "guidance.n_g=5");
  EXPECT_EQ(x.sets[1], "estimator.q_range=2.0");
  EXPECT_EQ(x.sets[2], "monte_carlo.seed=1");
}

TEST_F(ComparePlanTest, CustomizeBaseReachesEveryVariantBeforeItsSets) {
  ComparePlan plan;
  int calls = 0;
  const Status s = Load(R"(
[monte_carlo]
runs = 50
[compare]
baseline = "a"
[[compare.variant]]
name = "a"
set = { "guidance.n_g" = 5.0 }
[[compare.variant]]
name = "b"
)",
                        plan, [&calls](Config& c) {
                          ++calls;
                          EXPECT_EQ(c.monte_carlo.runs, 50);  // file first
                          c.monte_carlo.runs = 7;
                          c.monte_carlo.seed = 9;
                          c.monte_carlo.threads = 2;
                          return ApplySetting("guidance.n_g=3", c);
                        });
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(calls, 1);
  for (const Config* c :
       {&plan.base, &plan.variants[0].config, &plan.variants[1].config}) {
    EXPECT_EQ(c->monte_carlo.runs, 7);
    EXPECT_EQ(c->monte_carlo.seed, 9);
    EXPECT_EQ(c->monte_carlo.threads, 2);
  }
  EXPECT_DOUBLE_EQ(plan.base.guidance.n_g, 3.0);
  EXPECT_DOUBLE_EQ(plan.variants[0].config.guidance.n_g, 5.0);
  EXPECT_DOUBLE_EQ(plan.variants[1].config.guidance.n_g, 3.0);
}

TEST_F(ComparePlanTest, CustomizeBaseErrorIsReturned) {
  ComparePlan plan;
  const Status s = Load(kTwoVariants, plan, [](Config&) {
    return Status::Error("--runs: must be positive");
  });
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(), "--runs: must be positive");
}

TEST_F(ComparePlanTest, OpenLoopSetsTheBeliefOfEveryVariant) {
  ComparePlan plan;
  const Status s = Load(R"(
[compare]
baseline = "b"
mode = "open_loop"
[[compare.variant]]
name = "a"
[[compare.variant]]
name = "b"
set = { "estimator.obstacles" = "batch_smoother" }
)",
                        plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(plan.mode, CompareMode::kOpenLoop);
  EXPECT_EQ(plan.baseline_index, 1);
  for (const CompareVariant& v : plan.variants) {
    EXPECT_EQ(v.config.sim.belief, BeliefSource::kTruthWithTracks) << v.name;
    EXPECT_EQ(v.config.sim.on_track_failure, TrackFailurePolicy::kFreezeTrack)
        << v.name;
  }
  EXPECT_EQ(plan.base.sim.belief, BeliefSource::kEstimated);
  EXPECT_EQ(plan.variants[1].config.estimator.obstacles, "batch_smoother");
}

TEST_F(ComparePlanTest, OpenLoopAcceptsTruthWithTracksInTheBase) {
  ComparePlan plan;
  const Status ok = Load(R"(
[sim]
belief = "truth_with_tracks"
[compare]
baseline = "a"
mode = "open_loop"
[[compare.variant]]
name = "a"
)",
                         plan);
  ASSERT_TRUE(ok.ok()) << ok.reason();
  EXPECT_EQ(plan.variants[0].config.sim.belief, BeliefSource::kTruthWithTracks);
}

TEST_F(ComparePlanTest, ReadsSequentialOptions) {
  ComparePlan plan;
  const Status s = Load(std::string(kTwoVariants) + R"(
[compare.sequential]
enabled = true
batch = 100
max_runs = 100
width = 5
)",
                        plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_TRUE(plan.sequential.enabled);
  EXPECT_EQ(plan.sequential.batch, 100);
  EXPECT_EQ(plan.sequential.max_runs, 100);
  EXPECT_DOUBLE_EQ(plan.sequential.width, 5.0);
}

TEST_F(ComparePlanTest, BaseErrorsKeepTheFileLineNumbers) {
  ComparePlan plan;
  // Line 12 holds the bad value, after the [compare] tables.
  const Status s = Load(R"([compare]
baseline = "a"
[[compare.variant]]
name = "a"
description = """
two
lines"""
set = { "guidance.n_g" = 5.0 }

[sim]
arrival_radius = 5.0
dt = -1.0
)",
                        plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find((dir_ / "plan.toml").string() + ":12: sim.dt"),
            std::string::npos)
      << s.reason();
}

TEST_F(ComparePlanTest, AcceptsInlineDottedAndSubTableForms) {
  ComparePlan plan;
  const Status s = Load(R"(compare.baseline = "b"
[[compare.variant]]
name = "a"
set = { "guidance.law" = "ngg" }
[sim]
arrival_radius = 5.0
[[compare.variant]]
name = "b"
[compare.variant.set]
"guidance.n_g" = 4.0
)",
                        plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  ASSERT_EQ(plan.variants.size(), 3u);  // a, b, the reference
  EXPECT_EQ(plan.baseline_index, 1);
  EXPECT_EQ(plan.variants[0].config.guidance.law, GuidanceLawKind::kNgg);
  EXPECT_DOUBLE_EQ(plan.variants[1].config.guidance.n_g, 4.0);
  EXPECT_DOUBLE_EQ(plan.variants[1].config.sim.arrival_radius, 5.0);

  // The same layout keeps the file's line numbers in base messages.
  const Status bad = Load(R"(compare = { baseline = "a", variant = [
  { name = "a" },
] }
[sim]
dt = -1.0
)",
                          plan);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.reason().find("plan.toml:5: sim.dt"), std::string::npos)
      << bad.reason();
}

TEST_F(ComparePlanTest, UnknownBaseKeyIsRejectedLikeConfig) {
  ComparePlan plan;
  const Status s =
      Load(std::string("[sim]\ncolour = 1\n") + kTwoVariants, plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find(":2: unknown key 'sim.colour'"), std::string::npos)
      << s.reason();
}

TEST_F(ComparePlanTest, MissingFileNamesThePath) {
  ComparePlan plan;
  const std::string path = (dir_ / "absent.toml").string();
  const Status s = LoadComparePlan(path, nullptr, plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find(path), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("cannot open"), std::string::npos) << s.reason();
}

TEST_F(ComparePlanTest, SyntaxErrorNamesThePathAndLine) {
  ComparePlan plan;
  const Status s = Load("[compare]\nbaseline = \"a\nmode = 1\n", plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find((dir_ / "plan.toml").string() + ":2"),
            std::string::npos)
      << s.reason();
  EXPECT_NE(s.reason().find("TOML syntax error"), std::string::npos)
      << s.reason();
}

TEST_F(ComparePlanTest, PlanIsUnchangedOnError) {
  ComparePlan plan;
  plan.source = "before";
  plan.baseline = "kept";
  const Status s = Load(R"(
[compare]
baseline = "a"
[[compare.variant]]
name = "a"
[[compare.variant]]
name = "b"
set = { "estimator.q_range" = -1.0 }
)",
                        plan);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(plan.source, "before");
  EXPECT_EQ(plan.baseline, "kept");
  EXPECT_TRUE(plan.variants.empty());
}

TEST(VariantName, AllowsOnlyDirectorySafeNames) {
  EXPECT_TRUE(IsValidVariantName("spherical_dgg"));
  EXPECT_TRUE(IsValidVariantName("v1.2-b"));
  EXPECT_FALSE(IsValidVariantName(""));
  EXPECT_FALSE(IsValidVariantName("."));
  EXPECT_FALSE(IsValidVariantName(".."));
  EXPECT_FALSE(IsValidVariantName("a/b"));
  EXPECT_FALSE(IsValidVariantName("a b"));
}

// A bad plan (and optionally an overlay "over.toml" beside it) and the
// pieces of the message it must give; the loader's own messages give the
// line (":3: ..."), the plan's checks the file.
struct BadPlan {
  std::string name;
  std::string plan;
  std::vector<std::string> expected;
  std::string overlay = "";
};

std::string Variants(const std::string& a_extra, const std::string& b_extra) {
  return "[[compare.variant]]\nname = \"a\"\n" + a_extra +
         "\n[[compare.variant]]\nname = \"b\"\n" + b_extra + "\n";
}

// Lines 1-2; Variants("", "") then fills lines 3-8.
const std::string kHead = "[compare]\nbaseline = \"a\"\n";
const std::string kSequential =
    kHead + Variants("", "") + "[compare.sequential]\n";  // line 9

class BadComparePlanTest : public ComparePlanTest,
                           public ::testing::WithParamInterface<BadPlan> {};

TEST_P(BadComparePlanTest, FailsNamingTheKey) {
  const BadPlan& bad = GetParam();
  if (!bad.overlay.empty()) Write("over.toml", bad.overlay);
  ComparePlan plan;
  const Status s = Load(bad.plan, plan);
  ASSERT_FALSE(s.ok()) << bad.plan;
  for (const std::string& expected : bad.expected) {
    EXPECT_NE(s.reason().find(expected), std::string::npos)
        << "message: " << s.reason() << "\nexpected: " << expected;
  }
  EXPECT_TRUE(s.reason().starts_with((dir_ / "plan.toml").string() + ":"))
      << s.reason();
  EXPECT_TRUE(plan.variants.empty());
}

INSTANTIATE_TEST_SUITE_P(
    ComparePlan, BadComparePlanTest,
    ::testing::Values(
        BadPlan{"NoCompareSection",
                "[sim]\ndt = 0.02\n",
                {"plan.toml: compare: the [compare] section is missing or "
                 "empty"}},
        BadPlan{"CompareNotATable",
                "compare = 3\n",
                {"plan.toml:1: compare: expected a table, got an integer"}},
        BadPlan{"UnknownCompareKey",
                kHead + "colour = \"red\"\n" + Variants("", ""),
                {"plan.toml:3: unknown key 'compare.colour'"}},
        BadPlan{
            "NoVariants", kHead, {"plan.toml: compare.variant: none given"}},
        BadPlan{"EmptyVariantArray",
                kHead + "variant = []\n",
                {"plan.toml: compare.variant: none given"}},
        BadPlan{"VariantNotAnArray",
                kHead + "[compare.variant]\nname = \"a\"\n",
                {"plan.toml:3: compare.variant: expected an array of tables "
                 "([[compare.variant]]), got a table"}},
        BadPlan{"VariantNotATable",
                kHead + "variant = [1]\n",
                {"plan.toml:3: compare.variant[0]: expected a table, got an "
                 "integer"}},
        BadPlan{"MissingBaseline",
                "[compare]\n" + Variants("", ""),
                {"plan.toml: compare.baseline: required"}},
        BadPlan{"BaselineNotAString",
                "[compare]\nbaseline = 1\n" + Variants("", ""),
                {"plan.toml:2: compare.baseline: expected a string, got an "
                 "integer"}},
        BadPlan{"UnknownBaseline",
                "[compare]\nbaseline = \"y\"\n" + Variants("", ""),
                {"plan.toml: compare.baseline: no variant named \"y\" "
                 "(variants: a, b)"}},
        BadPlan{"UnknownMode",
                kHead + "mode = \"x\"\n" + Variants("", ""),
                {"plan.toml:3: compare.mode: \"x\" is not allowed; allowed: "
                 "closed_loop | open_loop"}},
        BadPlan{"ModeNotAString",
                kHead + "mode = true\n" + Variants("", ""),
                {"plan.toml:3: compare.mode: expected a string, got a "
                 "boolean"}},
        BadPlan{"ClosedLoopOnTruth",
                "[sim]\nbelief = \"truth\"\n" + kHead + Variants("", ""),
                {"plan.toml: compare.mode: closed_loop"}},
        BadPlan{"OpenLoopOnTruth",
                "[sim]\nbelief = \"truth\"\n" + kHead +
                    "mode = \"open_loop\"\n" + Variants("", ""),
                {"plan.toml: compare.mode: open_loop"}},
        BadPlan{"WidthZero",
                kSequential + "width = 0\n",
                {"plan.toml:10: compare.sequential.width: value 0 is out of "
                 "range; allowed range (0, 100]"}},
        BadPlan{"WidthAbove100",
                kSequential + "width = 100.5\n",
                {"plan.toml:10: compare.sequential.width: value 100.5 is out "
                 "of range; allowed range (0, 100]"}},
        BadPlan{"WidthNotANumber",
                kSequential + "width = \"10\"\n",
                {"plan.toml:10: compare.sequential.width: expected a number, "
                 "got a string"}},
        BadPlan{"BatchZero",
                kSequential + "batch = 0\n",
                {"plan.toml:10: compare.sequential.batch: value 0 is out of "
                 "range; allowed range [1, 100000000]"}},
        BadPlan{"MaxRunsBelowBatch",
                kSequential + "batch = 300\nmax_runs = 299\n",
                {"plan.toml: compare.sequential.max_runs: must be >= "
                 "compare.sequential.batch (300), got 299"}},
        BadPlan{"BatchNotAnInteger",
                kSequential + "batch = 2.5\n",
                {"plan.toml:10: compare.sequential.batch: expected an "
                 "integer, got a float"}},
        BadPlan{"EnabledNotABoolean",
                kSequential + "enabled = \"yes\"\n",
                {"plan.toml:10: compare.sequential.enabled: expected true or "
                 "false"}},
        BadPlan{"UnknownSequentialKey",
                kSequential + "steps = 3\n",
                {"plan.toml:10: unknown key 'compare.sequential.steps'"}},
        BadPlan{"SequentialNotATable",
                kHead + "sequential = true\n" + Variants("", ""),
                {"plan.toml:3: compare.sequential: expected a table, got a "
                 "boolean"}},
        BadPlan{"UnknownVariantKey",
                kHead + Variants("", "") +
                    "[[compare.variant]]\nname = \"c\"\n"
                    "[[compare.variant]]\nname = \"d\"\ncolour = \"red\"\n",
                {"plan.toml:13: unknown key 'compare.variant[3].colour'"}},
        BadPlan{
            "DuplicateName",
            kHead + Variants("", "") + "[[compare.variant]]\nname = \"a\"\n",
            {"plan.toml: compare.variant[2].name: duplicate variant name "
             "\"a\""}},
        BadPlan{"MissingName",
                kHead + "[[compare.variant]]\ndescription = \"x\"\n",
                {"plan.toml: compare.variant[0].name: required"}},
        BadPlan{"NameNotAString",
                kHead + "[[compare.variant]]\nname = 3\n",
                {"plan.toml:4: compare.variant[0].name: expected a string, "
                 "got an integer"}},
        BadPlan{"NameWithSlash",
                "[compare]\nbaseline = \"../a\"\n[[compare.variant]]\nname = "
                "\"../a\"\n",
                {"plan.toml: compare.variant[0].name: \"../a\" is not a valid "
                 "name"}},
        BadPlan{"NameDotDot",
                "[compare]\nbaseline = \"..\"\n[[compare.variant]]\nname = "
                "\"..\"\n",
                {"plan.toml: compare.variant[0].name: \"..\" is not a valid "
                 "name"}},
        BadPlan{"EmptyName",
                kHead + "[[compare.variant]]\nname = \"\"\n",
                {"plan.toml: compare.variant[0].name: required"}},
        BadPlan{"DescriptionNotAString",
                kHead + Variants("description = 1", ""),
                {"plan.toml:5: compare.variant[0].description: expected a "
                 "string"}},
        BadPlan{"SetOutOfRange",
                kHead + Variants("", "set = { \"estimator.q_range\" = -1 }"),
                {"plan.toml: compare.variant[1].set.estimator.q_range: value "
                 "-1 is out of range"}},
        BadPlan{"SetUnknownKey",
                kHead + Variants("set = { \"guidance.lw\" = \"ngg\" }", ""),
                {"plan.toml: compare.variant[0].set.guidance.lw: unknown key "
                 "'guidance.lw'"}},
        BadPlan{"SetBadChoice",
                kHead + Variants("set = { \"guidance.law\" = \"zzz\" }", ""),
                {"plan.toml: compare.variant[0].set.guidance.law: \"zzz\" is "
                 "not allowed"}},
        BadPlan{"SetWrongType",
                kHead + Variants("set = { \"guidance.latch\" = 1 }", ""),
                {"plan.toml: compare.variant[0].set.guidance.latch: expected "
                 "true or false, got an integer"}},
        BadPlan{
            "SetArrayValue",
            kHead + Variants("set = { \"estimator.q_range\" = [1, 2] }", ""),
            {"plan.toml:5: compare.variant[0].set.estimator.q_range: expected "
             "a string, number or boolean, got an array",
             "quote a dotted key", "put arrays and tables in an overlay"}},
        BadPlan{"SetTableValue",
                kHead + Variants("set = { guidance.law = \"ngg\" }", ""),
                {"plan.toml:5: compare.variant[0].set.guidance: expected a "
                 "string, number or boolean, got a table",
                 "quote a dotted key: \"a.b\" = value"}},
        BadPlan{"SetNotATable",
                kHead + Variants("set = \"x=1\"", ""),
                {"plan.toml:5: compare.variant[0].set: expected a table"}},
        BadPlan{"SetChangesCompare",
                kHead + Variants("set = { \"compare.baseline\" = \"b\" }", ""),
                {"plan.toml: compare.variant[0].set.compare.baseline: changes "
                 "the compare section"}},
        BadPlan{"OverlayMissing",
                kHead + Variants("overlays = [\"none.toml\"]", ""),
                {"plan.toml: compare.variant[0].overlays[0]: ",
                 "none.toml: cannot open config file (No such file or "
                 "directory)"}},
        BadPlan{"OverlayIsADirectory",
                kHead + Variants("overlays = [\".\"]", ""),
                {"plan.toml: compare.variant[0].overlays[0]: ",
                 ": not a regular file (a directory)"}},
        BadPlan{"OverlayEmptyPath",
                kHead + Variants("overlays = [\"\"]", ""),
                {"plan.toml: compare.variant[0].overlays[0]: empty path"}},
        BadPlan{"OverlayBadKey",
                kHead + Variants("", "overlays = [\"over.toml\"]"),
                {"plan.toml: compare.variant[1].overlays[0]: ",
                 "over.toml:2: unknown key 'guidance.lw'"},
                "[guidance]\nlw = 1\n"},
        BadPlan{"OverlayKeyWithTooManyParts",
                kHead + Variants("", "overlays = [\"over.toml\"]"),
                {"plan.toml: compare.variant[1].overlays[0]: ",
                 "over.toml:2: a dotted key or table header with more than 32 "
                 "parts (the limit is 32)"},
                "[sim]\n" + std::string("a") +
                    [] {
                      std::string parts;
                      for (int i = 0; i < 40; ++i) parts += ".a";
                      return parts;
                    }() +
                    " = 1\n"},
        BadPlan{"OverlaySetsCompare",
                kHead + Variants("overlays = [\"over.toml\"]", ""),
                {"plan.toml: compare.variant[0].overlays[0]: changes the "
                 "compare section"},
                "[compare]\nbaseline = \"b\"\n"},
        BadPlan{"OverlaysNotAnArray",
                kHead + Variants("overlays = \"over.toml\"", ""),
                {"plan.toml:5: compare.variant[0].overlays: expected an array "
                 "of strings"}},
        BadPlan{"OverlayNotAString",
                kHead + Variants("overlays = [1]", ""),
                {"plan.toml:5: compare.variant[0].overlays: expected an array "
                 "of strings, got an element that is an integer"}},
        BadPlan{"SetChangesSeed",
                kHead + Variants("", "set = { \"monte_carlo.seed\" = 7 }"),
                {"plan.toml: compare.variant[1]: changes monte_carlo.seed "
                 "(from 1 to 7); all variants run the same runs of the same "
                 "world (common random numbers)"}},
        BadPlan{"SetChangesTheWorldsCamera",
                kHead + Variants("", "set = { \"camera.m0\" = 10.0 }"),
                {"plan.toml: compare.variant[1]: changes camera.m0"}},
        BadPlan{"SetChangesTheScenario",
                kHead + Variants("", "set = { \"scenario.obstacles\" = 2 }"),
                {"plan.toml: compare.variant[1]: changes scenario.obstacles"}},
        BadPlan{"SetChangesTheTimeStep",
                kHead + Variants("set = { \"sim.dt\" = 0.01 }", ""),
                {"plan.toml: compare.variant[0]: changes sim.dt"}},
        BadPlan{"OverlayChangesRuns",
                kHead + Variants("overlays = [\"over.toml\"]", ""),
                {"plan.toml: compare.variant[0]: changes monte_carlo.runs "
                 "(from 1000 to 3); all variants run the same runs"},
                "[monte_carlo]\nruns = 3\n"},
        BadPlan{"SetChangesBelief",
                kHead + Variants("set = { \"sim.belief\" = \"truth\" }", ""),
                {"plan.toml: compare.variant[0]: changes sim.belief"}},
        BadPlan{"OpenLoopVariantChangesBelief",
                kHead + "mode = \"open_loop\"\n" +
                    Variants("",
                             "set = { \"sim.belief\" = "
                             "\"truth_with_tracks\" }"),
                {"plan.toml: compare.variant[1]: changes sim.belief"}},
        BadPlan{"VariantFailsValidation",
                kHead + Variants("",
                                 "set = { \"track.prerun_duration\" = "
                                 "400.0 }"),
                {"plan.toml: compare.variant[1]: variant \"b\": "
                 "track.prerun_duration"}},
        BadPlan{"BaseBadValue",
                "[guidance]\nlaw = \"zzz\"\n" + kHead + Variants("", ""),
                {"plan.toml:2: guidance.law: \"zzz\" is not allowed"}},
        BadPlan{"BaseFailsValidation",
                "[camera]\nrate_hz = 7.0\n" + kHead + Variants("", ""),
                {"plan.toml: the base config: camera.rate_hz"}}),
    [](const ::testing::TestParamInfo<BadPlan>& info) {
      return info.param.name;
    });

// An overlay is read like --overlay: at most 4 MiB (the limit itself is
// read), and so is the comparison config.
TEST_F(ComparePlanTest, OverlaysAndThePlanObeyTheConfigFileLimits) {
  const std::string at_limit = "#" + std::string(kMaxConfigFileBytes - 2, 'x');
  Write("at_limit.toml", at_limit + "\n");
  Write("over_limit.toml", at_limit + "x\n");
  const std::string plan_text =
      kHead + Variants("overlays = [\"at_limit.toml\"]",
                       "overlays = [\"over_limit.toml\"]");
  ComparePlan plan;
  Status s = Load(plan_text, plan);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(), (dir_ / "plan.toml").string() +
                            ": compare.variant[1].overlays[0]: " +
                            (dir_ / "over_limit.toml").string() +
                            ": 4194305 bytes; a config file may have at most "
                            "4194304 bytes (4 MiB)");
  // The same message as --overlay gives.
  Config config;
  EXPECT_NE(
      s.reason().find(
          ApplyTomlFile((dir_ / "over_limit.toml").string(), config).reason()),
      std::string::npos);
  ASSERT_TRUE(
      Load(kHead + Variants("overlays = [\"at_limit.toml\"]", ""), plan).ok());

  const std::string big = Write("big.toml", plan_text + "#" + at_limit + "\n");
  s = LoadComparePlan(big, nullptr, plan);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find(big + ": "), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("a config file may have at most"),
            std::string::npos)
      << s.reason();
  s = LoadComparePlan(dir_.string(), nullptr, plan);
  EXPECT_EQ(s.reason(), dir_.string() + ": not a regular file (a directory)");
}

TEST_F(ComparePlanTest, SetOnTheCommandLineReachesTheCompareSection) {
  ComparePlan plan;
  const Status s = Load(kTwoVariants, plan, [](Config& c) {
    if (Status set = ApplySetting("compare.baseline=b", c); !set.ok()) {
      return set;
    }
    return ApplySetting("compare.mode=open_loop", c);
  });
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(plan.baseline, "b");
  EXPECT_EQ(plan.baseline_index, 1);
  EXPECT_EQ(plan.mode, CompareMode::kOpenLoop);
  EXPECT_EQ(plan.base.compare.baseline, "b");
}

TEST_F(ComparePlanTest, TheBaseKeepsTheSectionAndVariantsDoNot) {
  ComparePlan plan;
  ASSERT_TRUE(Load(std::string(kTwoVariants) +
                       "[compare.sequential]\nenabled = true\nbatch = 10\n",
                   plan)
                  .ok());
  ASSERT_EQ(plan.base.compare.variants.size(), 2u);
  EXPECT_EQ(plan.base.compare.variants[1].name, "b");
  EXPECT_EQ(plan.base.compare.variants[1].set,
            (Settings{{"guidance.law", "\"ngg\""}}));
  EXPECT_EQ(plan.base.compare.sequential.batch, 10);
  EXPECT_EQ(plan.sequential, plan.base.compare.sequential);
  for (const CompareVariant& v : plan.variants) {
    EXPECT_EQ(v.config.compare, CompareOptions{}) << v.name;
  }
}

// The sensing imperfections draw from streams of their own: a variant may
// set them (camera.m0 stays refused, SetChangesTheWorldsCamera above).
TEST_F(ComparePlanTest, AVariantMaySetTheSensingImperfections) {
  ComparePlan plan;
  const Status s = Load(R"(
[compare]
baseline = "a"

[[compare.variant]]
name = "a"

[[compare.variant]]
name = "b"
set = { "camera.detection_probability" = 0.8, "camera.latency_s" = 0.1, "camera.image_pixels" = 640, "navigation.position_sigma" = 1.0 }
)",
                        plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(plan.variants[1].config.camera.detection_probability, 0.8);
  EXPECT_EQ(plan.variants[1].config.camera.latency_s, 0.1);
  EXPECT_EQ(plan.variants[1].config.navigation.position_sigma, 1.0);
  EXPECT_EQ(plan.variants[0].config.camera.detection_probability, 1.0);
}

// The detect-and-avoid studies: closed loop with the perfect-information
// reference last; the tuned ones plan a tuning study for every other
// variant with the same budget; the uncertainty-aware variants are valid.
TEST(ShippedComparisonStudies, TheDetectAndAvoidStudiesLoad) {
  const std::filesystem::path dir =
      std::filesystem::path(AVOIDLAB_SOURCE_DIR) / "experiments" / "studies";
  for (const char* name :
       {"intruders_closed_loop.toml", "intruders_avoidds_closed_loop.toml",
        "uncertainty_aware_guidance.toml",
        "uncertainty_aware_guidance_tuned.toml",
        "uncertainty_aware_guidance_table2_tuned.toml"}) {
    ComparePlan plan;
    const Status s = LoadComparePlan((dir / name).string(), {}, plan);
    ASSERT_TRUE(s.ok()) << name << ": " << s.reason();
    EXPECT_EQ(plan.mode, CompareMode::kClosedLoop) << name;
    EXPECT_EQ(plan.base.monte_carlo.runs, 500) << name;
    ASSERT_EQ(plan.reference_index, static_cast<int>(plan.variants.size()) - 1)
        << name;
    EXPECT_EQ(plan.variants.back().config.sim.belief, BeliefSource::kTruth);
    int aware = 0;
    for (const CompareVariant& v : plan.variants) {
      EXPECT_TRUE(v.config.Validate().ok()) << name << " " << v.name;
      aware += v.config.guidance.z_position > 0.0;
    }
    EXPECT_GE(aware, 2) << name;
    std::vector<VariantTuning> tunings;
    EXPECT_TRUE(PlanVariantTunings(plan, tunings).ok()) << name;
    EXPECT_EQ(tunings.size(),
              plan.base.compare.tune_each ? plan.variants.size() - 1 : 0u)
        << name;
  }
}

// The two small-UAS follow-ups: the pre-run weave and the carried eq 27,
// each variant valid and flown both ways, the reference with the
// baseline's pre-run and smoothing on the truth.
TEST(ShippedComparisonStudies, TheWeaveAndCarriedSmoothingStudiesLoad) {
  const std::filesystem::path dir =
      std::filesystem::path(AVOIDLAB_SOURCE_DIR) / "experiments" / "studies";
  for (const char* name :
       {"prerun_weave_intruders.toml", "intruders_closed_loop_carried.toml"}) {
    ComparePlan plan;
    const Status s = LoadComparePlan((dir / name).string(), {}, plan);
    ASSERT_TRUE(s.ok()) << name << ": " << s.reason();
    EXPECT_EQ(plan.base.monte_carlo.runs, 500) << name;
    ASSERT_EQ(plan.variants.size(), 5u) << name;
    ASSERT_EQ(plan.reference_index, 4) << name;
    const Config& reference = plan.variants.back().config;
    EXPECT_EQ(reference.sim.belief, BeliefSource::kTruth) << name;
    int on = 0;
    for (const CompareVariant& v : plan.variants) {
      EXPECT_TRUE(v.config.Validate().ok()) << name << " " << v.name;
      EXPECT_EQ(v.config.scenario.family, EncounterFamily::kIntruder);
      if (&v == &plan.variants.back()) continue;
      on += v.config.guidance.prerun_weave_acceleration > 0.0 ||
            v.config.track.smoothing_carries_velocity;
    }
    EXPECT_EQ(on, 2) << name;
    EXPECT_TRUE(reference.guidance.prerun_weave_acceleration > 0.0 ||
                reference.track.smoothing_carries_velocity)
        << name;
  }
}

// The sensor study: every imperfection is a variant of the ideal camera on
// the same runs (its keys are the sensing ones compare lets a variant
// change), each variant valid, the reference on the ideal camera.
TEST(ShippedComparisonStudies, TheSensorImperfectionsStudyLoads) {
  const std::filesystem::path path =
      std::filesystem::path(AVOIDLAB_SOURCE_DIR) / "experiments" / "studies" /
      "sensor_imperfections.toml";
  ComparePlan plan;
  const Status s = LoadComparePlan(path.string(), {}, plan);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(plan.baseline, "ideal");
  int imperfect = 0;
  for (const CompareVariant& v : plan.variants) {
    EXPECT_TRUE(v.config.Validate().ok()) << v.name;
    const CameraOptions& c = v.config.camera;
    imperfect += c.detection_probability < 1.0 || c.detection_range_m > 0.0 ||
                 c.image_pixels > 0 || c.latency_s > 0.0 ||
                 v.config.navigation.enabled();
  }
  EXPECT_EQ(imperfect, 9);
  const Config& reference = plan.variants.back().config;
  EXPECT_EQ(reference.sim.belief, BeliefSource::kTruth);
  EXPECT_EQ(reference.camera.detection_probability, 1.0);
}

// Every registered estimator of a still object under both guidance laws, so
// a new one joins the shipped studies of the paper's still world; the tuned
// study has each with DGG and plans a tuning study for each. Moving-state
// estimators fly the moving-world studies instead.
// The bearings-only benchmark's studies: the scripted family open loop,
// 500 runs, the moving-state estimator against still-object ones, each
// variant's config valid.
TEST(ShippedComparisonStudies, TheBearingsOnlyBenchmarkLoads) {
  const std::filesystem::path dir =
      std::filesystem::path(AVOIDLAB_SOURCE_DIR) / "experiments" / "studies";
  for (const char* name : {"bearings_only_benchmark_moderate.toml",
                           "bearings_only_benchmark_harder.toml"}) {
    ComparePlan plan;
    const Status s = LoadComparePlan((dir / name).string(), {}, plan);
    ASSERT_TRUE(s.ok()) << name << ": " << s.reason();
    EXPECT_EQ(plan.base.scenario.family, EncounterFamily::kScripted) << name;
    EXPECT_EQ(plan.mode, CompareMode::kOpenLoop) << name;
    EXPECT_EQ(plan.base.monte_carlo.runs, 500) << name;
    EXPECT_EQ(plan.baseline, "cv_ekf") << name;
    for (const CompareVariant& v : plan.variants) {
      EXPECT_TRUE(v.config.Validate().ok()) << name << " " << v.name;
    }
  }
}

TEST(ShippedComparisonStudies, LoadWithEveryEstimatorTwiceOnTheSameRuns) {
  const std::filesystem::path dir =
      std::filesystem::path(AVOIDLAB_SOURCE_DIR) / "experiments" / "studies";
  int studies = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (!name.starts_with("compare_") || entry.path().extension() != ".toml") {
      continue;
    }
    ComparePlan plan;
    const Status s = LoadComparePlan(entry.path().string(), {}, plan);
    ASSERT_TRUE(s.ok()) << s.reason();
    const bool tuned = name.ends_with("_tuned.toml");
    const auto still = std::count_if(
        RegisteredEstimators().begin(), RegisteredEstimators().end(),
        [](const EstimatorRegistration& e) {
          return e.state == EstimatedState::kPosition;
        });
    // Closed loop adds the perfect-information reference.
    const bool closed = plan.mode == CompareMode::kClosedLoop;
    EXPECT_EQ(plan.variants.size(),
              static_cast<std::size_t>((tuned ? 1 : 2) * still + closed))
        << name;
    EXPECT_EQ(plan.reference_index,
              closed ? static_cast<int>(plan.variants.size()) - 1 : -1)
        << name;
    EXPECT_EQ(plan.base.compare.tune_each, tuned) << name;
    std::vector<VariantTuning> tunings;
    const Status planned = PlanVariantTunings(plan, tunings);
    EXPECT_TRUE(planned.ok()) << name << ": " << planned.reason();
    EXPECT_EQ(plan.baseline, "spherical_dgg") << name;
    EXPECT_EQ(plan.base.monte_carlo.runs, 500) << name;
    EXPECT_EQ(plan.mode == CompareMode::kOpenLoop,
              name.find("open_loop") != std::string::npos)
        << name;
    ++studies;
  }
  EXPECT_EQ(studies, 5);
}

}  // namespace
}  // namespace avoidlab
