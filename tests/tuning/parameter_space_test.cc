#include "avoidlab/tuning/parameter_space.h"

#include <gtest/gtest.h>

#include <cmath>

#include "avoidlab/config/config_access.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/estimators/batch_smoother_options.h"
#include "tests/tuning/test_support.h"

namespace avoidlab {
namespace {

Parameter Make(double lo, double hi, SearchScale scale, bool integer,
               double start) {
  return testing::MakeParameter("test.x", lo, hi, scale, start, integer);
}

TEST(Parameter, LinearRoundTrips) {
  const Parameter p = Make(-2.0, 6.0, SearchScale::kLinear, false, 1.0);
  EXPECT_EQ(p.ToUnit(-2.0), 0.0);
  EXPECT_EQ(p.ToUnit(6.0), 1.0);
  EXPECT_DOUBLE_EQ(p.ToUnit(2.0), 0.5);
  for (double x : {-2.0, -1.25, 0.0, 1.0, 3.3, 6.0}) {
    EXPECT_NEAR(p.ToPhysical(p.ToUnit(x)), x, 1e-15 * 8.0) << x;
  }
  for (double u : {0.0, 0.1, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(p.ToUnit(p.ToPhysical(u)), u, 1e-15) << u;
  }
}

TEST(Parameter, LogRoundTripsAndIsLinearInTheExponent) {
  const Parameter p = Make(1e-8, 1e-1, SearchScale::kLog, false, 0.025);
  EXPECT_EQ(p.ToPhysical(0.0), 1e-8);
  EXPECT_EQ(p.ToPhysical(1.0), 1e-1);
  // Each seventh of the unit interval is one decade.
  EXPECT_NEAR(std::log10(p.ToPhysical(3.0 / 7.0)), -5.0, 1e-12);
  for (double x : {1e-8, 3e-7, 1e-4, 0.025, 0.0999, 0.1}) {
    EXPECT_NEAR(p.ToPhysical(p.ToUnit(x)) / x, 1.0, 1e-13) << x;
  }
  // The start comes back bit for bit, so an untouched coordinate keeps the
  // config's value exactly.
  EXPECT_EQ(p.ToPhysical(p.ToUnit(0.025)), 0.025);
}

TEST(Parameter, IntegerRoundsAndRoundTripsExactly) {
  const Parameter p = Make(1.0, 10.0, SearchScale::kLinear, true, 1.0);
  for (int k = 1; k <= 10; ++k) {
    EXPECT_EQ(p.ToPhysical(p.ToUnit(k)), k);
  }
  EXPECT_EQ(p.ToPhysical(0.5), 6.0);  // 5.5 rounds away from zero
  EXPECT_EQ(p.ToPhysical(0.49), 5.0);
  const Parameter q = Make(1.0, 1000.0, SearchScale::kLog, true, 10.0);
  for (int k : {1, 2, 10, 31, 999, 1000}) {
    EXPECT_EQ(q.ToPhysical(q.ToUnit(k)), k);
  }
  EXPECT_EQ(std::floor(q.ToPhysical(0.37)), q.ToPhysical(0.37));
}

TEST(Parameter, ClampsOutsideTheBox) {
  const Parameter p = Make(0.0, 1.0, SearchScale::kLinear, false, 0.5);
  EXPECT_EQ(p.ToPhysical(-0.5), 0.0);
  EXPECT_EQ(p.ToPhysical(1.5), 1.0);
  EXPECT_EQ(p.ToUnit(7.0), 1.0);
}

TEST(ParameterSpace, DefaultSpaceOfTheSphericalEkf) {
  ParameterSpace space;
  ASSERT_TRUE(ParameterSpace::Build(Config{}, space).ok());
  std::vector<std::string> keys;
  for (const Parameter& p : space.parameters()) keys.push_back(p.key);
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "estimator.q_range", "estimator.q_azimuth",
                      "estimator.q_elevation", "estimator.a1", "estimator.a2",
                      "estimator.a3", "estimator.e_r_fraction", "estimator.m0",
                      "estimator.delta"}));
  EXPECT_EQ(space.parameters()[0].start, 0.2);
  EXPECT_EQ(space.parameters()[1].scale, SearchScale::kLog);
}

TEST(ParameterSpace, DefaultSpaceFollowsTheConfiguredEstimator) {
  Config c;
  c.estimator.obstacles = c.estimator.destination = "cartesian_ekf";
  ParameterSpace space;
  ASSERT_TRUE(ParameterSpace::Build(c, space).ok());
  std::vector<std::string> keys;
  for (const Parameter& p : space.parameters()) keys.push_back(p.key);
  EXPECT_EQ(keys, (std::vector<std::string>{
                      "estimator.a1", "estimator.a2", "estimator.a3",
                      "estimator.e_r_fraction", "estimator.m0",
                      "estimator.delta", "estimator.cartesian.q_position"}));
}

TEST(ParameterSpace, ExplicitKeysOverridesAndIntegers) {
  Config c;
  c.tuning.parameters = {"track.update_every", "default", "estimator.a1"};
  c.tuning.bounds["estimator.a1"] = {0.01, 5.0, SearchScale::kLinear};
  ParameterSpace space;
  ASSERT_TRUE(ParameterSpace::Build(c, space).ok());
  ASSERT_EQ(space.size(), 10);  // no repeats
  EXPECT_EQ(space.parameters()[0].key, "track.update_every");
  EXPECT_TRUE(space.parameters()[0].integer);
  const Parameter& a1 = space.parameters()[4];
  EXPECT_EQ(a1.key, "estimator.a1");
  EXPECT_EQ(a1.lo, 0.01);
  EXPECT_EQ(a1.hi, 5.0);
  EXPECT_EQ(a1.scale, SearchScale::kLinear);
}

// Every declared tunable: finite bounds, lo < hi, inside the allowed range,
// positive for log scale, and the built-in default inside them (the search
// starts there).
TEST(ParameterSpace, EveryDeclaredTunableIsSearchable) {
  for (const char* kind :
       {"spherical_ekf", "cartesian_ekf", "batch_smoother"}) {
    Config c;
    c.estimator.obstacles = c.estimator.destination = kind;
    c.estimator.Section<BatchSmootherOptions>().robust_loss =
        RobustLoss::kHuber;
    for (const ConfigKey& k : TunableKeys(c)) {
      const Tunable& t = *k.tunable;
      EXPECT_TRUE(std::isfinite(t.lo) && std::isfinite(t.hi)) << k.key;
      EXPECT_LT(t.lo, t.hi) << k.key;
      EXPECT_TRUE(k.range.Contains(t.lo) && k.range.Contains(t.hi)) << k.key;
      if (t.scale == SearchScale::kLog) {
        EXPECT_GT(t.lo, 0.0) << k.key;
      }
      if (!k.applies) continue;
      c.tuning.parameters = {k.key};
      ParameterSpace space;
      EXPECT_TRUE(ParameterSpace::Build(c, space).ok()) << k.key;
    }
  }
}

struct BadSpace {
  const char* name;
  std::vector<std::string> settings;
  const char* needle;
};

class ParameterSpaceErrors : public ::testing::TestWithParam<BadSpace> {};

TEST_P(ParameterSpaceErrors, NameTheKeyAndSayWhy) {
  Config c;
  for (const std::string& s : GetParam().settings) {
    ASSERT_TRUE(ApplySetting(s, c).ok()) << s;
  }
  ParameterSpace space;
  const Status s = ParameterSpace::Build(c, space);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find(GetParam().needle), std::string::npos)
      << s.reason();
}

INSTANTIATE_TEST_SUITE_P(
    All, ParameterSpaceErrors,
    ::testing::Values(
        BadSpace{"Unknown",
                 {R"(tuning.parameters=["estimator.q_rnage"])"},
                 "unknown key 'estimator.q_rnage'"},
        BadSpace{"NotTunable",
                 {R"(tuning.parameters=["sim.dt"])"},
                 "'sim.dt' is not tunable"},
        BadSpace{"DoesNotApply",
                 {R"(tuning.parameters=["estimator.cartesian.q_position"])"},
                 "applies only when a track uses cartesian_ekf"},
        BadSpace{"Inverted",
                 {"tuning.bounds.estimator.a1.lo=5",
                  "tuning.bounds.estimator.a1.hi=0.5"},
                 "tuning.bounds.estimator.a1: search bounds log [5, 0.5] are "
                 "inverted"},
        BadSpace{"OutsideValidity",
                 {"tuning.bounds.estimator.delta.hi=1.5"},
                 "leave the allowed range (0, 1)"},
        BadSpace{"LogNotPositive",
                 {"tuning.bounds.estimator.q_range.lo=0"},
                 "log scale needs lo > 0"},
        BadSpace{"Infinite",
                 {"tuning.bounds.estimator.q_range.hi=inf"},
                 "must be finite"},
        BadSpace{"NotSearched",
                 {"tuning.bounds.guidance.n_g.lo=2"},
                 "'guidance.n_g' is not one of the searched parameters"},
        BadSpace{"StartOutside",
                 {"estimator.q_range=0"},
                 "estimator.q_range: the config's value 0"},
        BadSpace{"IntegerBounds",
                 {R"(tuning.parameters=["track.update_every"])",
                  "tuning.bounds.track.update_every.hi=2.5"},
                 "must be whole numbers"},
        BadSpace{
            "Empty", {"tuning.parameters=[]"}, "tuning.parameters: empty"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ConfigAccess, TypedSetAgreesWithSetFlag) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"estimator.q_range", 1.5e-3},
      {"estimator.delta", 0.95},
      {"track.update_every", 3.0},
      {"estimator.cartesian.q_position", 0.0},
      {"guidance.n_g", 12.0}};
  for (const auto& [key, value] : cases) {
    Config typed, flag;
    ASSERT_TRUE(SetNumber(typed, key, value).ok()) << key;
    ASSERT_TRUE(ApplySetting(key + "=" + FormatReal(value), flag).ok()) << key;
    EXPECT_EQ(DumpConfigToml(typed), DumpConfigToml(flag)) << key;
    double back = -1.0;
    ASSERT_TRUE(GetNumber(typed, key, back).ok());
    EXPECT_EQ(back, value);
  }
}

TEST(ConfigAccess, RejectsLikeTheSetFlag) {
  const std::vector<std::pair<std::string, double>> cases = {
      {"estimator.delta", 1.5},
      {"track.update_every", 0.0},
      {"sim.dt", std::nan("")}};
  for (const auto& [key, value] : cases) {
    Config typed, flag;
    const Status a = SetNumber(typed, key, value);
    const Status b = ApplySetting(key + "=" + FormatReal(value), flag);
    ASSERT_FALSE(a.ok()) << key;
    ASSERT_FALSE(b.ok()) << key;
    // The --set message is the typed one behind "--set key=value: ".
    EXPECT_NE(b.reason().find(a.reason()), std::string::npos)
        << a.reason() << " | " << b.reason();
    EXPECT_EQ(DumpConfigToml(typed), DumpConfigToml(Config{}));
  }
  Config c;
  EXPECT_NE(SetNumber(c, "track.update_every", 2.5)
                .reason()
                .find("expected an integer"),
            std::string::npos);
  EXPECT_NE(SetNumber(c, "estimator.q_rnage", 1.0).reason().find("unknown key"),
            std::string::npos);
  EXPECT_NE(SetNumber(c, "guidance.law", 1.0).reason().find("not a number"),
            std::string::npos);
}

}  // namespace
}  // namespace avoidlab
