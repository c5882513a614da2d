// Every registration's `reads` is what the estimator reads: changing a group
// of shared beliefs it does not declare leaves its closed-loop runs bit for
// bit the same (so the group's tunables are dead dimensions and must not
// apply), and changing a group it declares changes them.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/record/runs_csv.h"

namespace avoidlab {
namespace {

// Settings that change each group's keys (and no key of another group:
// m0 and width_of_view_deg belong to two groups and are left alone).
std::vector<std::string> PerturbationOf(SharedBelief group) {
  switch (group) {
    case SharedBelief::kProcessNoise:
      return {"estimator.q_range=2", "estimator.q_azimuth=0.25",
              "estimator.q_elevation=0.25"};
    case SharedBelief::kRangePrior:
      return {"estimator.a1=0.3", "estimator.e_r_fraction=0.9"};
    case SharedBelief::kAnglePrior:
      return {"estimator.a2=8", "estimator.a3=8"};
    case SharedBelief::kMeasurementNoise:
      return {"estimator.delta=0.95"};
    case SharedBelief::kPropagator:
      return {"estimator.propagator=rk4", "estimator.rk4_substeps=3",
              "estimator.rk4_covariance=joint"};
  }
  return {};
}

// runs.csv rows of runs 0..1 of every track flying `name`.
std::string Rows(const std::string& name,
                 const std::vector<std::string>& settings) {
  Config config;
  config.estimator.obstacles = name;
  config.estimator.destination = name;
  // Fewer particles, fewer smoother solves and the first 12 s of the
  // flight (the runs end as timeouts): what a filter reads does not depend
  // on them, and the test stays short under the sanitizers.
  for (const char* s : {"estimator.particle_filter.particles=100",
                        "estimator.smoother.cadence=50", "sim.time_limit=12"}) {
    EXPECT_TRUE(ApplySetting(s, config).ok()) << s;
  }
  for (const std::string& s : settings) {
    const Status status = ApplySetting(s, config);
    EXPECT_TRUE(status.ok()) << status.reason();
  }
  EXPECT_TRUE(config.Validate().ok());
  std::string rows;
  for (std::uint64_t run = 0; run < 2; ++run) {
    rows += RunsCsvRow(RunEpisode(config, 11, run), {1, false});
  }
  return rows;
}

TEST(SharedBeliefs, EveryRegistrationReadsWhatItDeclaresAndNothingElse) {
  for (const EstimatorRegistration& e : RegisteredEstimators()) {
    const std::string base = Rows(e.name, {});
    for (int g = 0; g < static_cast<int>(kSharedBeliefNames.size()); ++g) {
      const auto group = static_cast<SharedBelief>(g);
      const bool changed = Rows(e.name, PerturbationOf(group)) != base;
      EXPECT_EQ(changed, e.Reads(group))
          << e.name << " " << kSharedBeliefNames[g] << ": "
          << (changed ? "changes the runs but is not declared"
                      : "is declared but changes nothing");
    }
  }
}

}  // namespace
}  // namespace avoidlab
