#include "avoidlab/config/config_io.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "avoidlab/config/config_access.h"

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

// A [compare] section with two variants, settings of every scalar type and
// text that needs escaping.
Config WithComparison() {
  Config c;
  c.compare.baseline = "b";
  c.compare.mode = CompareMode::kOpenLoop;
  c.compare.sequential.enabled = true;
  c.compare.sequential.batch = 7;
  c.compare.sequential.width = 2.5;
  CompareVariantOptions a;
  a.name = "a";
  a.description = "two\nlines, \"quoted\"";
  a.overlays = {"x.toml", "sub/y z.toml"};
  a.set = {{"guidance.law", "\"ngg\""},      {"estimator.q_range", "0.5"},
           {"guidance.n_g", "5.0"},          {"track.update_every", "3"},
           {"guidance.latch", "true"},       {"sim.arrival_radius", "-0.0"},
           {"tuning.objective", "\"a\\nb\""}};
  CompareVariantOptions b;
  b.name = "b";
  c.compare.variants = {a, b};
  return c;
}

TEST(ConfigIo, CompareSectionReadsBackFromTheDump) {
  const Config c = WithComparison();
  const std::string dumped = DumpConfigToml(c);
  EXPECT_NE(dumped.find("\n[compare]\n"), std::string::npos) << dumped;
  EXPECT_NE(dumped.find("\n[[compare.variant]]\n"), std::string::npos);
  EXPECT_NE(dumped.find("\nset = { \"guidance.law\" = \"ngg\", "
                        "\"estimator.q_range\" = 0.5, \"guidance.n_g\" = "
                        "5.0, "),
            std::string::npos)
      << dumped;
  Config back;
  const Status s = ApplyTomlText(dumped, "dump", back);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(back.compare, c.compare);
  EXPECT_EQ(DumpConfigToml(back), dumped);
  EXPECT_EQ(ConfigToJson(back), ConfigToJson(c));
  // Keys of [compare] after [[compare.variant]] in the declaration order
  // would still land under [compare]: every key reads back, so the
  // sequential section did too.
  EXPECT_EQ(back.compare.sequential.batch, 7);
}

TEST(ConfigIo, EmptyListOfTablesIsDumpedAsAnEmptyArray) {
  Config c = WithComparison();
  const std::string with = DumpConfigToml(c);
  c.compare.variants.clear();
  const std::string dumped = DumpConfigToml(c);
  EXPECT_NE(dumped.find("\nvariant = []\n"), std::string::npos) << dumped;
  EXPECT_EQ(dumped.find("\n[[compare.variant]]\n"), std::string::npos);
  // Read onto a config with variants, the empty array clears them.
  Config back = WithComparison();
  ASSERT_TRUE(ApplyTomlText(dumped, "dump", back).ok());
  EXPECT_TRUE(back.compare.variants.empty());
  EXPECT_NE(with, dumped);
}

TEST(ConfigIo, SettingValuesThatAreNotTomlAreDumpedAsStrings) {
  Config c;
  c.compare.variants.resize(1);
  c.compare.variants[0].set = {{"guidance.law", "ngg"},
                               {"estimator.q_range", "1\nx = 2"}};
  Config back;
  const Status s = ApplyTomlText(DumpConfigToml(c), "dump", back);
  ASSERT_TRUE(s.ok()) << s.reason();
  EXPECT_EQ(back.compare.variants[0].set,
            (Settings{{"guidance.law", "\"ngg\""},
                      {"estimator.q_range", "\"1\\nx = 2\""}}));
}

TEST(ConfigIo, SettingsKeepTheOrderWritten) {
  Config c;
  const Status s = ApplyTomlText(
      "[[compare.variant]]\n"
      "set = { \"z.z\" = 1, \"a.a\" = \"x\", \"m.m\" = 2.0 }\n"
      "[[compare.variant]]\n"
      "[compare.variant.set]\n"
      "\"y\" = true\n"
      "b = -0.0\n"
      "\"k\" = 1e300\n"
      "\"c\" = 'lit\\eral'\n",
      "t.toml", c);
  ASSERT_TRUE(s.ok()) << s.reason();
  ASSERT_EQ(c.compare.variants.size(), 2u);
  EXPECT_EQ(c.compare.variants[0].set,
            (Settings{{"z.z", "1"}, {"a.a", "\"x\""}, {"m.m", "2.0"}}));
  EXPECT_EQ(c.compare.variants[1].set, (Settings{{"y", "true"},
                                                 {"b", "-0.0"},
                                                 {"k", "1e+300"},
                                                 {"c", "\"lit\\\\eral\""}}));
}

TEST(ConfigIo, AListOfTablesIsReplacedByADocumentThatHasOne) {
  Config c = WithComparison();
  ASSERT_TRUE(ApplyTomlText("[guidance]\nn_g = 4.0\n", "t.toml", c).ok());
  EXPECT_EQ(c.compare, WithComparison().compare);
  ASSERT_TRUE(
      ApplyTomlText("[[compare.variant]]\nname = \"c\"\n", "t.toml", c).ok());
  ASSERT_EQ(c.compare.variants.size(), 1u);
  CompareVariantOptions only_name;
  only_name.name = "c";
  EXPECT_EQ(c.compare.variants[0], only_name);
  // Through --set too, as an array of inline tables.
  ASSERT_TRUE(ApplySetting("compare.variant=[{ name = \"d\" }, {}]", c).ok());
  ASSERT_EQ(c.compare.variants.size(), 2u);
  EXPECT_EQ(c.compare.variants[0].name, "d");
  EXPECT_EQ(c.compare.variants[1], CompareVariantOptions{});
}

TEST(ConfigIo, CompareSectionAsJson) {
  const nlohmann::json j = ConfigToJson(WithComparison())["compare"];
  EXPECT_EQ(j["baseline"], "b");
  EXPECT_EQ(j["mode"], "open_loop");
  EXPECT_EQ(j["sequential"]["batch"], 7);
  ASSERT_TRUE(j["variant"].is_array());
  ASSERT_EQ(j["variant"].size(), 2u);
  const nlohmann::json& a = j["variant"][0];
  EXPECT_EQ(a["name"], "a");
  EXPECT_EQ(a["overlays"], nlohmann::json({"x.toml", "sub/y z.toml"}));
  ASSERT_EQ(a["set"].size(), 7u);
  EXPECT_EQ(a["set"][0],
            nlohmann::json({{"key", "guidance.law"}, {"value", "ngg"}}));
  EXPECT_EQ(a["set"][1]["value"], 0.5);
  EXPECT_TRUE(a["set"][2]["value"].is_number_float());
  EXPECT_EQ(a["set"][3]["value"], 3);
  EXPECT_TRUE(a["set"][3]["value"].is_number_integer());
  EXPECT_EQ(a["set"][4]["value"], true);
  EXPECT_EQ(a["set"][6]["value"], "a\nb");
  EXPECT_EQ(j["variant"][1],
            nlohmann::json({{"name", "b"},
                            {"description", ""},
                            {"overlays", nlohmann::json::array()},
                            {"set", nlohmann::json::array()}}));
}

TEST(ConfigIo, KeysListTheElementsOfAListOnce) {
  std::map<std::string, ConfigKey> keys;
  int names = 0;
  for (const ConfigKey& k : ListConfigKeys(WithComparison())) {
    EXPECT_EQ(k.key.find("variant[0]"), std::string::npos) << k.key;
    EXPECT_EQ(k.key.find("variant[1]"), std::string::npos) << k.key;
    if (k.key == "compare.variant[].name") ++names;
    keys[k.key] = k;
  }
  EXPECT_EQ(names, 1);
  const ConfigKey& list = keys["compare.variant"];
  EXPECT_EQ(list.type, "table list");
  EXPECT_EQ(list.allowed, "[[compare.variant]] tables");
  EXPECT_TRUE(list.default_value.starts_with(
      "[{ name = \"a\", description = \"two\\nlines, \\\"quoted\\\"\", "
      "overlays = [\"x.toml\", \"sub/y z.toml\"], set = { \"guidance.law\" "
      "= \"ngg\", "))
      << list.default_value;
  EXPECT_TRUE(list.default_value.ends_with(
      "}, { name = \"b\", description = \"\", overlays = [], set = {} }]"))
      << list.default_value;
  // The element keys: type, doc and a default element's value.
  EXPECT_EQ(keys["compare.variant[].name"].type, "text");
  EXPECT_EQ(keys["compare.variant[].name"].default_value, "\"\"");
  EXPECT_FALSE(keys["compare.variant[].name"].doc.empty());
  EXPECT_EQ(keys["compare.variant[].overlays"].type, "text list");
  EXPECT_EQ(keys["compare.variant[].set"].type, "settings table");
  EXPECT_EQ(keys["compare.variant[].set"].default_value, "{}");
  EXPECT_EQ(keys["compare.sequential.width"].allowed, "(0, 100]");
  EXPECT_EQ(ListConfigKeys(Config{}).size(),
            ListConfigKeys(WithComparison()).size());
}

// An options struct with a list of tables of ranged fields.
struct Item {
  long long n = 1;
  double x = 0.5;
  void DescribeFields(FieldVisitor& v) {
    v.Integer({"n", 1, 9, "a count"}, n);
    v.Real({"x", Closed(0.0, 1.0), "", "a fraction"}, x);
  }
};
struct Items {
  std::vector<Item> items;
  void DescribeFields(FieldVisitor& v) {
    TableListMember(v, {"item", "the items"}, items);
  }
};

TEST(Fields, RangeChecksReachListElements) {
  Items o;
  o.items.resize(3);
  EXPECT_TRUE(CheckOptionFields(o, "top").ok());
  o.items[2].x = 2.0;
  EXPECT_EQ(CheckOptionFields(o, "top").reason(),
            "top.item[2].x: value 2 is out of range; allowed range [0, 1]");
  o.items[1].n = 0;
  EXPECT_EQ(CheckOptionFields(o, "").reason(),
            "item[1].n: value 0 is out of range; allowed range [1, 9]");
}

TEST(ConfigAccess, NumbersOfListElementsByIndex) {
  const Config c = WithComparison();
  double x = 0.0;
  ASSERT_TRUE(GetNumber(c, "compare.sequential.batch", x).ok());
  EXPECT_EQ(x, 7.0);
  EXPECT_EQ(GetNumber(c, "compare.variant[1].name", x).reason(),
            "compare.variant[1].name: is text, not a number");
  EXPECT_EQ(GetNumber(c, "compare.variant[2].name", x).reason(),
            "unknown key 'compare.variant[2].name'");
  EXPECT_EQ(GetNumber(c, "compare.variant", x).reason(),
            "compare.variant: is a list of tables, not a number");
  EXPECT_EQ(GetNumber(c, "compare.variant[0].set", x).reason(),
            "compare.variant[0].set: is a table, not a number");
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
        BadCase{"UnknownKey",
                "[estimator]\nq_rnage = 1.0\n",
                {"unknown key 'estimator.q_rnage'", "bad.toml:2"}},
        BadCase{"UnknownSection",
                "[estimatr]\nq_range = 1.0\n",
                {"unknown key 'estimatr'", ""}},
        BadCase{"UnknownTopLevelKey", "top = 1\n", {"unknown key 'top'", ""}},
        BadCase{"WrongTypeForReal",
                "[estimator]\na1 = \"big\"\n",
                {"estimator.a1: expected a number", "(0, inf)"}},
        BadCase{"NaN", "[estimator]\na1 = nan\n", {"estimator.a1", "NaN"}},
        BadCase{"OutOfRange",
                "[estimator]\na1 = -2.0\n",
                {"estimator.a1: value -2 is out of range", "(0, inf)"}},
        BadCase{
            "Infinity", "[camera]\ndelta = inf\n", {"camera.delta", "(0, 1)"}},
        BadCase{"IntegerOutOfRange",
                "[scenario]\nobstacles = 9\n",
                {"scenario.obstacles", "[1, 8]"}},
        BadCase{"FloatForInteger",
                "[scenario]\nobstacles = 1.5\n",
                {"scenario.obstacles: expected an integer", ""}},
        BadCase{"UnknownChoice",
                "[guidance]\nlaw = \"pn\"\n",
                {"guidance.law", "allowed: dgg | ngg"}},
        BadCase{"IntegerForBoolean",
                "[guidance]\nlatch = 1\n",
                {"guidance.latch: expected true or false", ""}},
        BadCase{"ScalarForTable",
                "estimator = 3\n",
                {"estimator: expected a table", ""}},
        BadCase{
            "SyntaxError", "[estimator\n", {"bad.toml:1", "TOML syntax error"}},
        BadCase{"UnknownKeyInAListElement",
                "[[compare.variant]]\nname = \"a\"\n[[compare.variant]]\n"
                "name = \"b\"\ncolour = 1\n",
                {"bad.toml:5: unknown key 'compare.variant[1].colour'", ""}},
        BadCase{"WrongTypeInAListElement",
                "[[compare.variant]]\nname = \"a\"\n[[compare.variant]]\n"
                "overlays = \"x.toml\"\n",
                {"bad.toml:4: compare.variant[1].overlays: expected an array "
                 "of strings, got a string",
                 ""}},
        BadCase{"ListElementNotATable",
                "[compare]\nvariant = [{}, 2]\n",
                {"bad.toml:2: compare.variant[1]: expected a table, got an "
                 "integer",
                 ""}},
        BadCase{"TableForAListOfTables",
                "[compare.variant]\nname = \"a\"\n",
                {"bad.toml:1: compare.variant: expected an array of tables "
                 "([[compare.variant]]), got a table",
                 ""}},
        BadCase{"ArrayInASettingsTable",
                "[[compare.variant]]\nset = { \"a.b\" = 1, \"c\" = [1] }\n",
                {"bad.toml:2: compare.variant[0].set.c: expected a string, "
                 "number or boolean, got an array (quote a dotted key: \"a.b\" "
                 "= value; put arrays and tables in an overlay)",
                 ""}},
        BadCase{"UnquotedDottedKeyInASettingsTable",
                "[[compare.variant]]\nset = { guidance.law = \"ngg\" }\n",
                {"bad.toml:2: compare.variant[0].set.guidance: expected a "
                 "string, number or boolean, got a table",
                 "quote a dotted key"}},
        BadCase{"ScalarForASettingsTable",
                "[[compare.variant]]\nset = 1\n",
                {"bad.toml:2: compare.variant[0].set: expected a table of "
                 "\"key.path\" = value, got an integer",
                 ""}},
        BadCase{"SequentialBatchOutOfRange",
                "[compare.sequential]\nbatch = 0\n",
                {"bad.toml:2: compare.sequential.batch: value 0 is out of "
                 "range; allowed range [1, 100000000]",
                 ""}}),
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
  EXPECT_NE(ApplySetting("estimator.nope=1", c)
                .reason()
                .find("unknown key 'estimator.nope'"),
            std::string::npos);
  EXPECT_NE(ApplySetting("estimator.a1=abc", c)
                .reason()
                .find("estimator.a1: expected a number"),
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
