// The estimator registry seen from a plug-in: a registration's section
// reaches --set, the key listing, the tuning space and the factory; refused
// registrations name both parties; unknown names list the registered ones.
// Its own binary: the registrations here stay out of the other suites.

#include "avoidlab/estimators/estimator_registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <string>

#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/estimators/cartesian_ekf.h"
#include "avoidlab/estimators/ukf_options.h"
#include "avoidlab/tuning/parameter_space.h"

namespace avoidlab {
namespace {

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

struct ProbeOptions {
  double gain = 0.5;
  int depth = 3;
  void DescribeFields(FieldVisitor& v) {
    v.Real({"gain", Closed(0.0, 1.0), "", "A gain.", SearchLinear(0.1, 0.9)},
           gain);
    IntegerMember(v, {"depth", 1, 10, "A depth."}, depth);
  }
};

// A Cartesian EKF that records the options its factory was given.
double g_last_gain = -1.0;
EstimatorRegistration Probe(std::string name, std::string section = "probe") {
  return {
      .name = std::move(name),
      .description = "probe",
      .sections = {MakeOptionsSection<ProbeOptions>(std::move(section),
                                                    "Probe options.")},
      .make = [](const EstimatorBeliefs& shared,
                 const EstimatorSections& own) -> std::unique_ptr<Estimator> {
        g_last_gain = own.Get<ProbeOptions>().gain;
        return std::make_unique<CartesianEkf>(shared, CartesianEkfOptions{});
      },
      .memory =
          [](const EstimatorSections& own) {
            return TrackMemory{
                .bytes_per_bearing = 100.0,
                .bearings_held = 1.0 * own.Get<ProbeOptions>().depth,
                .setting = "estimator.probe.depth"};
          },
  };
}

class Registry : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(RegisterEstimator(Probe("probe")).ok());
  }
};

TEST_F(Registry, BuiltinsComeFirstThenPlugins) {
  const auto names = RegisteredEstimatorNames();
  ASSERT_GE(names.size(), 9u);
  EXPECT_EQ(names.front(), "spherical_ekf");
  EXPECT_EQ(names.back(), "probe");
  EXPECT_NE(FindEstimator("probe"), nullptr);
  EXPECT_EQ(FindEstimator("nope"), nullptr);
}

TEST_F(Registry, PluginSectionIsAConfigSection) {
  Config config;
  EXPECT_EQ(config.estimator.Section<ProbeOptions>().gain, 0.5);
  ASSERT_TRUE(ApplySetting("estimator.obstacles=probe", config).ok());
  ASSERT_TRUE(ApplySetting("estimator.probe.gain=0.25", config).ok());
  EXPECT_EQ(config.estimator.Section<ProbeOptions>().gain, 0.25);
  // Out of range: the key and the allowed range, nothing changed.
  const Status bad = ApplySetting("estimator.probe.gain=2", config);
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(Contains(bad.reason(), "estimator.probe.gain")) << bad.reason();
  EXPECT_TRUE(Contains(bad.reason(), "[0, 1]")) << bad.reason();
  EXPECT_EQ(config.estimator.Section<ProbeOptions>().gain, 0.25);
  // The factory gets the config's value.
  const auto e = MakeEstimator("probe", config.estimator);
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(g_last_gain, 0.25);
  // Listed, documented, in the dump that reads back.
  bool listed = false;
  for (const ConfigKey& k : ListConfigKeys(config)) {
    listed = listed || k.key == "estimator.probe.depth";
  }
  EXPECT_TRUE(listed);
  const std::string toml = DumpConfigToml(config);
  EXPECT_TRUE(Contains(toml, "[estimator.probe]")) << toml;
  Config back;
  ASSERT_TRUE(ApplyTomlText(toml, "dump", back).ok());
  EXPECT_EQ(back.estimator.Section<ProbeOptions>().gain, 0.25);
  EXPECT_EQ(back.estimator.obstacles, "probe");
}

TEST_F(Registry, PluginTunableJoinsTheDefaultSpaceWhenFlown) {
  Config config;
  auto keys = [&config] {
    ParameterSpace space;
    EXPECT_TRUE(ParameterSpace::Build(config, space).ok());
    std::vector<std::string> k;
    for (const Parameter& p : space.parameters()) k.push_back(p.key);
    return k;
  };
  std::vector<std::string> before = keys();
  EXPECT_EQ(std::count(before.begin(), before.end(), "estimator.probe.gain"),
            0);
  config.estimator.obstacles = "probe";
  std::vector<std::string> after = keys();
  EXPECT_EQ(std::count(after.begin(), after.end(), "estimator.probe.gain"), 1);
}

TEST_F(Registry, TheDefaultSpaceHasOnlyTheSharedBeliefsItReads) {
  // A filter that reads only the R_k model: the prior weights and Q are
  // dead dimensions for it, so they neither join its default space nor
  // apply in the key table.
  ASSERT_TRUE(
      RegisterEstimator(
          {.name = "reads_r_only",
           .description = "probe",
           .reads = {SharedBelief::kMeasurementNoise},
           .native_components = {"x [m]", "y [m]", "z [m]"},
           .make = [](const EstimatorBeliefs& shared,
                      const EstimatorSections&) -> std::unique_ptr<Estimator> {
             return std::make_unique<CartesianEkf>(shared,
                                                   CartesianEkfOptions{});
           }})
          .ok());
  Config config;
  config.estimator.obstacles = "reads_r_only";
  config.estimator.destination = "reads_r_only";
  ParameterSpace space;
  ASSERT_TRUE(ParameterSpace::Build(config, space).ok());
  std::vector<std::string> keys;
  for (const Parameter& p : space.parameters()) keys.push_back(p.key);
  EXPECT_EQ(keys,
            (std::vector<std::string>{"estimator.m0", "estimator.delta"}));
  for (const ConfigKey& k : ListConfigKeys(config)) {
    if (k.key == "estimator.a1" || k.key == "estimator.q_range") {
      EXPECT_FALSE(k.applies) << k.key;
      EXPECT_FALSE(Contains(k.condition, "reads_r_only")) << k.condition;
    }
    if (k.key == "estimator.delta") {
      EXPECT_TRUE(k.applies);
      EXPECT_TRUE(Contains(k.condition, "reads_r_only")) << k.condition;
    }
  }
  // A track of spherical_ekf brings the prior weights back.
  config.estimator.destination = "spherical_ekf";
  ASSERT_TRUE(ParameterSpace::Build(config, space).ok());
  EXPECT_GT(space.parameters().size(), 2u);
}

TEST_F(Registry, RefusedRegistrationsNameBothParties) {
  const Status twice = RegisterEstimator(Probe("cartesian_ekf", "other"));
  ASSERT_FALSE(twice.ok());
  EXPECT_TRUE(Contains(twice.reason(), "cartesian_ekf is registered twice"))
      << twice.reason();
  EXPECT_TRUE(Contains(twice.reason(), "EKF on the obstacle's Cartesian"))
      << twice.reason();
  const Status shared_key = RegisterEstimator(Probe("probe2", "q_range"));
  ASSERT_FALSE(shared_key.ok());
  EXPECT_TRUE(Contains(shared_key.reason(), "estimator.q_range"))
      << shared_key.reason();
  // A different struct under the name of a built-in section.
  const Status section = RegisterEstimator(Probe("probe3", "ukf"));
  ASSERT_FALSE(section.ok());
  EXPECT_TRUE(Contains(section.reason(), "estimator.ukf")) << section.reason();
  EXPECT_TRUE(Contains(section.reason(), "ukf_spherical")) << section.reason();
  // The same struct under a second name.
  const Status renamed = RegisterEstimator(Probe("probe4", "probe_again"));
  ASSERT_FALSE(renamed.ok());
  EXPECT_TRUE(Contains(renamed.reason(), "estimator.probe"))
      << renamed.reason();
  EXPECT_FALSE(RegisterEstimator(Probe("Bad-Name")).ok());
  for (const char* refused : {"probe2", "probe3", "probe4", "Bad-Name"}) {
    EXPECT_EQ(FindEstimator(refused), nullptr) << refused;
  }
}

TEST_F(Registry, ASharedSectionOfTheSameStructIsShared) {
  EstimatorRegistration e = Probe("probe_ukf");
  e.sections.push_back(MakeOptionsSection<UkfOptions>());
  ASSERT_TRUE(RegisterEstimator(std::move(e)).ok());
  for (const RegisteredSection& s : RegisteredSections()) {
    if (s.section.name != "ukf") continue;
    EXPECT_EQ(s.users.back(), "probe_ukf");
  }
}

TEST_F(Registry, UnknownNamesListTheRegisteredOnes) {
  Config config;
  const Status set = ApplySetting("estimator.destination=nope", config);
  ASSERT_FALSE(set.ok());
  EXPECT_TRUE(Contains(set.reason(), "estimator.destination")) << set.reason();
  EXPECT_TRUE(Contains(set.reason(), "probe")) << set.reason();
  config.estimator.obstacles = "nope";  // set by a program, not parsed
  const Status valid = config.Validate();
  ASSERT_FALSE(valid.ok());
  EXPECT_TRUE(Contains(valid.reason(), "estimator.obstacles: 'nope'"))
      << valid.reason();
  EXPECT_TRUE(Contains(valid.reason(), "spherical_ekf")) << valid.reason();
  // Still described (dumped, listed) as it is, for the message's sake.
  EXPECT_TRUE(Contains(DumpConfigToml(config), "obstacles = \"nope\""));
}

TEST_F(Registry, AFactoryIsGivenOnlyItsOwnSections) {
  const EstimatorOptions options;
  const EstimatorSections own =
      options.sections.Only(FindEstimator("probe")->sections);
  EXPECT_EQ(own.Get<ProbeOptions>().depth, 3);
  EXPECT_THROW(own.Get<UkfOptions>(), std::logic_error);
}

}  // namespace
}  // namespace avoidlab
