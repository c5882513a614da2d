#include "avoidlab/study/monte_carlo.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "avoidlab/episode/episode.h"
#include "avoidlab/estimators/particle_filter_options.h"
#include "avoidlab/record/record_codec.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/memory_preflight.h"

namespace avoidlab {
namespace {

std::string Csv(const std::vector<EpisodeResult>& results) {
  return RunsCsv(results, {1, false});
}

TEST(MonteCarlo, BitIdenticalForAnyThreadCount) {
  Config config;
  config.monte_carlo.runs = 24;
  config.monte_carlo.seed = 99;
  const std::string one = Csv(RunMonteCarlo(config, 1, {}));
  const std::string two = Csv(RunMonteCarlo(config, 2, {}));
  const std::string five = Csv(RunMonteCarlo(config, 5, {}));
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, five);
}

TEST(MonteCarlo, RunIMatchesASingleEpisode) {
  Config config;
  config.monte_carlo.runs = 6;
  config.monte_carlo.seed = 5;
  const auto results = RunMonteCarlo(config, 2, {});
  EXPECT_EQ(RunsCsvRow(results[4], {1, false}),
            RunsCsvRow(RunEpisode(config, 5, 4), {1, false}));
}

// Real runs with metrics: the binary codec (MPI) and runs.csv both give the
// record back.
TEST(MonteCarlo, RealRunsWithMetricsRoundTripThroughCodecAndCsv) {
  Config config;
  config.metrics.enabled = true;
  config.scenario.obstacles = 2;
  const RunsCsvLayout layout{2, true};
  for (std::uint64_t run : {0u, 3u}) {
    const EpisodeResult r = RunMonteCarloEpisode(config, run);
    ASSERT_TRUE(r.has_metrics);
    ASSERT_NE(r.series, nullptr);
    ASSERT_FALSE(r.series->samples[0].empty());
    std::string bytes;
    EncodeEpisodeResult(r, bytes);
    std::string_view in = bytes;
    EpisodeResult back;
    ASSERT_TRUE(DecodeEpisodeResult(in, back));
    std::string again;
    EncodeEpisodeResult(back, again);
    EXPECT_EQ(again, bytes);
    const std::string row = RunsCsvRow(r, layout);
    EXPECT_EQ(RunsCsvRow(back, layout), row);
    EpisodeResult read;
    ASSERT_TRUE(ParseRunsCsvRow(std::string_view(row).substr(0, row.size() - 1),
                                layout, read)
                    .ok());
    EXPECT_EQ(RunsCsvRow(read, layout), row);
  }
}

// Common random numbers: the world (scenario, camera noise, process noise)
// does not depend on the filter's parameters or the guidance law. With the
// pre-run identical (no guidance yet), every world quantity in the pre-run
// trace must agree bit for bit.
class WorldRecorder final : public EpisodeObserver {
 public:
  void OnStep(const EpisodeStep& step) override {
    if (step.closed_loop) return;
    positions.push_back(step.uav->position);
  }
  std::vector<Eigen::Vector3d> positions;
};

TEST(MonteCarlo, WorldIndependentOfFilterParameters) {
  Config a;
  Config b = a;
  b.estimator.q_range = 5.0;
  b.estimator.a1 = 0.3;
  b.guidance.law = GuidanceLawKind::kNgg;
  WorldRecorder ra, rb;
  const EpisodeResult x = RunEpisode(a, 3, 17, &ra);
  const EpisodeResult y = RunEpisode(b, 3, 17, &rb);
  ASSERT_FALSE(ra.positions.empty());
  EXPECT_EQ(ra.positions, rb.positions);
}

// The particle filter draws from its own stream (Stream::kEstimator, keyed
// by seed, run and object), never from the world's: the world of a run is
// the same bit for bit with particle_filter and with cartesian_ekf on every
// track. The pre-run (no guidance yet) flies the same UAV, so the bearings
// the camera hands the tracks are identical too.
class BearingRecorder final : public EpisodeObserver {
 public:
  void OnStart(const Scenario& scenario) override {
    obstacles.clear();
    for (const auto& o : scenario.obstacles) obstacles.push_back(o.position);
    range_guesses = scenario.range_guesses;
  }
  void OnStep(const EpisodeStep& step) override {
    if (step.closed_loop) return;
    positions.push_back(step.uav->position);
    for (const auto& s : step.sightings) {
      if (!s) continue;
      bearings.push_back(s->bearing.azimuth);
      bearings.push_back(s->bearing.elevation);
    }
  }
  std::vector<Eigen::Vector3d> obstacles, positions;
  std::vector<double> range_guesses, bearings;
};

TEST(MonteCarlo, ParticleFilterLeavesTheWorldsNoiseAlone) {
  Config ekf;
  ekf.scenario.obstacles = 2;
  ekf.estimator.obstacles = ekf.estimator.destination = "cartesian_ekf";
  Config pf = ekf;
  pf.estimator.obstacles = pf.estimator.destination = "particle_filter";
  pf.estimator.Section<ParticleFilterOptions>().particles = 250;
  for (std::uint64_t run : {0u, 5u}) {
    BearingRecorder a, b;
    (void)RunEpisode(ekf, 3, run, &a);
    (void)RunEpisode(pf, 3, run, &b);
    ASSERT_GT(a.bearings.size(), 100u);
    EXPECT_EQ(a.obstacles, b.obstacles);
    EXPECT_EQ(a.range_guesses, b.range_guesses);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.bearings, b.bearings) << "run " << run;
  }
}

// The particle filter's runs are bit-identical on 1 and 2 threads: its
// draws depend on (seed, run, object) and its own history only.
TEST(MonteCarlo, ParticleFilterBitIdenticalForAnyThreadCount) {
  Config config;
  config.monte_carlo.runs = 8;
  config.monte_carlo.seed = 21;
  config.estimator.obstacles = "particle_filter";
  config.estimator.Section<ParticleFilterOptions>().particles = 250;
  const auto one = RunMonteCarlo(config, 1, {});
  const auto two = RunMonteCarlo(config, 2, {});
  EXPECT_EQ(Csv(one), Csv(two));
}

// The memory preflight counts the particles a particle filter allocates
// when its track starts (TrackMemory::fixed_bytes, 168 bytes each) and
// names the setting when they dominate.
TEST(MonteCarlo, MemoryPreflightCountsTheParticles) {
  Config config;
  config.monte_carlo.runs = 10;
  config.estimator.obstacles = config.estimator.destination = "particle_filter";
  config.estimator.Section<ParticleFilterOptions>().particles = 100000;
  const MemoryEstimate m = EstimateMemory(config, {.threads = 2});
  EXPECT_GE(m.per_run_bytes, 2 * 168.0 * 100000);
  EXPECT_NE(m.largest_part.find("estimator.particle_filter.particles = 100000"),
            std::string::npos)
      << m.largest_part;
}

// Every step a filter reports as fine has a symmetric positive definite
// covariance; the runs that fail say so through their status.
class CovarianceChecker final : public EpisodeObserver {
 public:
  void OnStep(const EpisodeStep& step) override {
    for (const Track& t : *step.tracks) {
      if (!t.initialized()) continue;
      const Eigen::Matrix3d P = t.estimator().Native().P;
      ++checked;
      if ((P - P.transpose()).norm() > 1e-9 * P.norm()) ++asymmetric;
      if (Eigen::LLT<Eigen::Matrix3d>(P).info() != Eigen::Success) ++indefinite;
    }
  }
  long long checked = 0, asymmetric = 0, indefinite = 0;
};

TEST(MonteCarlo, SphericalEkfCovarianceSpdInEveryStep) {
  Config config;
  CovarianceChecker checker;
  for (int run = 0; run < 40; ++run) {
    (void)RunEpisode(config, 11, run, &checker);
  }
  EXPECT_GT(checker.checked, 40 * 1000);
  EXPECT_EQ(checker.asymmetric, 0);
  EXPECT_EQ(checker.indefinite, 0);
}

}  // namespace
}  // namespace avoidlab
