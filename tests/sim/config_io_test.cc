#include "sim/config_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace avoidlab {
namespace {

TEST(ConfigIo, DefaultIsValid) { EXPECT_TRUE(Config{}.Validate().ok()); }

TEST(ConfigIo, DumpReadsBackToTheSameConfig) {
  Config changed;
  changed.estimator.q_range = 0.123456789;
  changed.guidance.law = GuidanceLawKind::kNgg;
  changed.camera.field_of_view_gate = true;
  changed.scenario.obstacles = 2;
  changed.monte_carlo.seed = 77;
  const std::string dumped = DumpConfigToml(changed);
  Config back;
  ASSERT_TRUE(ApplyTomlText(dumped, "dump", back).ok());
  EXPECT_EQ(DumpConfigToml(back), dumped);
  EXPECT_EQ(back.estimator.q_range, 0.123456789);
  EXPECT_EQ(back.guidance.law, GuidanceLawKind::kNgg);
  EXPECT_TRUE(back.camera.field_of_view_gate);
  EXPECT_EQ(ConfigToJson(back), ConfigToJson(changed));
}

TEST(ConfigIo, AppliesKeysOneToOne) {
  Config c;
  ASSERT_TRUE(ApplyTomlText("[estimator]\na1 = 3\nq_range = 0.5\n"
                            "[guidance]\nlaw = \"ngg\"\nlatch = true\n",
                            "t.toml", c)
                  .ok());
  EXPECT_EQ(c.estimator.a1, 3.0);  // an integer is accepted for a real
  EXPECT_EQ(c.estimator.q_range, 0.5);
  EXPECT_EQ(c.guidance.law, GuidanceLawKind::kNgg);
  EXPECT_TRUE(c.guidance.latch);
}

struct BadCase {
  const char* name;
  const char* toml;
  const char* must_contain[2];
};

class ConfigIoErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(ConfigIoErrors, RejectedWithKeyPathAndConfigUnchanged) {
  Config c;
  const std::string before = DumpConfigToml(c);
  const Status s = ApplyTomlText(GetParam().toml, "bad.toml", c);
  ASSERT_FALSE(s.ok());
  for (const char* needle : GetParam().must_contain) {
    EXPECT_NE(s.reason().find(needle), std::string::npos)
        << "message: " << s.reason() << "\nexpected: " << needle;
  }
  EXPECT_EQ(DumpConfigToml(c), before);
}

INSTANTIATE_TEST_SUITE_P(
    AllErrorPaths, ConfigIoErrors,
    ::testing::Values(
        BadCase{"UnknownKey", "[estimator]\nq_rnage = 1.0\n",
                {"unknown key 'estimator.q_rnage'", "bad.toml:2"}},
        BadCase{"UnknownSection", "[estimatr]\nq_range = 1.0\n", {"unknown key 'estimatr'", ""}},
        BadCase{"UnknownTopLevelKey", "top = 1\n", {"unknown key 'top'", ""}},
        BadCase{"WrongTypeForReal", "[estimator]\na1 = \"big\"\n",
                {"estimator.a1: expected a number", "(0, inf)"}},
        BadCase{"NaN", "[estimator]\na1 = nan\n", {"estimator.a1", "NaN"}},
        BadCase{"OutOfRange", "[estimator]\na1 = -2.0\n",
                {"estimator.a1: value -2 is out of range", "(0, inf)"}},
        BadCase{"Infinity", "[camera]\ndelta = inf\n", {"camera.delta", "(0, 1)"}},
        BadCase{"IntegerOutOfRange", "[scenario]\nobstacles = 3\n",
                {"scenario.obstacles", "[1, 2]"}},
        BadCase{"FloatForInteger", "[scenario]\nobstacles = 1.5\n",
                {"scenario.obstacles: expected an integer", ""}},
        BadCase{"UnknownChoice", "[guidance]\nlaw = \"pn\"\n",
                {"guidance.law", "allowed: dgg | ngg"}},
        BadCase{"IntegerForBoolean", "[guidance]\nlatch = 1\n",
                {"guidance.latch: expected true or false", ""}},
        BadCase{"ScalarForTable", "estimator = 3\n", {"estimator: expected a table", ""}},
        BadCase{"SyntaxError", "[estimator\n",
                {"bad.toml:1", "TOML syntax error"}}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      return std::string(info.param.name);
    });

TEST(ConfigIo, SetAcceptsTomlValuesAndBareWords) {
  Config c;
  ASSERT_TRUE(ApplySetting("guidance.law=ngg", c).ok());
  EXPECT_EQ(c.guidance.law, GuidanceLawKind::kNgg);
  ASSERT_TRUE(ApplySetting("guidance.law=\"dgg\"", c).ok());
  EXPECT_EQ(c.guidance.law, GuidanceLawKind::kDgg);
  ASSERT_TRUE(ApplySetting("estimator.q_range=1e-3", c).ok());
  EXPECT_EQ(c.estimator.q_range, 1e-3);
  ASSERT_TRUE(ApplySetting("camera.field_of_view_gate=true", c).ok());
  EXPECT_TRUE(c.camera.field_of_view_gate);
}

TEST(ConfigIo, SetErrorsNameTheKey) {
  Config c;
  EXPECT_NE(ApplySetting("estimator.nope=1", c).reason().find(
                "unknown key 'estimator.nope'"),
            std::string::npos);
  EXPECT_NE(ApplySetting("estimator.a1=abc", c).reason().find(
                "estimator.a1: expected a number"),
            std::string::npos);
  EXPECT_NE(ApplySetting("estimator.a1", c).reason().find("key.path=value"),
            std::string::npos);
  EXPECT_NE(ApplySetting("sim.dt=nan", c).reason().find("NaN"),
            std::string::npos);
}

TEST(ConfigIo, CrossFieldConstraintsNameBothKeys) {
  Config c;
  c.camera.rate_hz = 30.0;  // 1/(30*0.02) is not a whole number of steps
  Status s = c.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("camera.rate_hz"), std::string::npos);
  c = Config{};
  c.camera.rate_hz = 25.0;
  EXPECT_TRUE(c.Validate().ok());
  EXPECT_EQ(c.CameraPeriodSteps(), 2);
  c = Config{};
  c.scenario.speed_u_min = 30.0;
  s = c.Validate();
  EXPECT_NE(s.reason().find("scenario.speed_u_min"), std::string::npos);
  c = Config{};
  c.track.prerun_duration = 400.0;
  s = c.Validate();
  EXPECT_NE(s.reason().find("track.prerun_duration"), std::string::npos);
  EXPECT_NE(s.reason().find("sim.time_limit"), std::string::npos);
}

TEST(ConfigIo, KeysListEveryFieldWithTunables) {
  const auto keys = ListConfigKeys(Config{});
  bool found_q = false;
  for (const ConfigKey& k : keys) {
    EXPECT_FALSE(k.doc.empty()) << k.key;
    if (k.key == "estimator.q_range") found_q = k.tunable.has_value();
  }
  EXPECT_TRUE(found_q);
  EXPECT_GT(keys.size(), 40u);
}

// The key table in docs/config.md is the generated one (regenerate it
// with `avoidlab config --keys` when a key changes).
TEST(ConfigIo, DocsKeyTableIsTheGeneratedOne) {
  std::ifstream in(std::string(AVOIDLAB_SOURCE_DIR) + "/docs/config.md");
  ASSERT_TRUE(in);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string doc = buffer.str();
  const std::string marker = "<!-- generated by `avoidlab config --keys` -->\n";
  const std::size_t start = doc.find(marker);
  ASSERT_NE(start, std::string::npos);
  const std::size_t begin = start + marker.size();
  const std::size_t end = doc.find("\n\n", begin);
  EXPECT_EQ(doc.substr(begin, end + 1 - begin), ConfigKeysMarkdown(Config{}))
      << "docs/config.md's key table is stale: replace it with the output of "
         "`avoidlab config --keys`";
}

}  // namespace
}  // namespace avoidlab
