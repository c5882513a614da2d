// The range-bias diagnostic: for every registered estimator, the track's
// range changes split by cause add up, with the error at the track's first
// sample, to the signed range error at every later sample; and a spherical-EKF
// study shows the drift the split exists for (updates moving the range estimate
// outwards on average).

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/config/config_access.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/metrics/track_metrics_recorder.h"

namespace avoidlab {
namespace {

RunSeries Record(const std::string& kind, std::uint64_t run) {
  Config config;
  config.sim.belief = BeliefSource::kTruthWithTracks;  // same flight
  config.sim.on_track_failure = TrackFailurePolicy::kFreezeTrack;
  config.estimator.obstacles = kind;
  config.estimator.destination = kind;
  config.metrics.enabled = true;
  // The split is exact for any N; 250 particles keep the test quick.
  EXPECT_TRUE(
      SetNumber(config, "estimator.particle_filter.particles", 250).ok());
  TrackMetricsRecorder recorder(config);
  RunEpisode(config, 11, run, &recorder);
  return recorder.TakeSeries();
}

TEST(RangeBias, TheSplitAddsUpToTheRangeError) {
  for (std::string_view name : RegisteredEstimatorNames()) {
    const std::string kind(name);
    for (std::uint64_t run : {0u, 4u}) {
      const RunSeries series = Record(kind, run);
      long long checked = 0;
      for (const auto& samples : series.samples) {
        if (samples.empty()) continue;
        const TrackSample& first = samples.front();
        EXPECT_EQ(first.range_by_updates, 0.0);
        EXPECT_EQ(first.range_prediction_excess, 0.0);
        EXPECT_EQ(first.range_by_reinitialization, 0.0);
        for (const TrackSample& s : samples) {
          // r_hat - r = (its value at the first sample) + the three parts.
          const double parts = s.range_by_updates + s.range_prediction_excess +
                               s.range_by_reinitialization;
          const double change = s.range_error - first.range_error;
          ASSERT_NEAR(change, parts, 1e-9 * (1.0 + std::abs(s.range_error)))
              << kind << " run " << run << " t " << s.t;
          ++checked;
        }
      }
      EXPECT_GT(checked, 1000);
    }
  }
}

// The mechanism of docs/estimators.md, measured: over 40 open-loop runs of
// the paper's filter, the updates move the obstacle's range estimate
// outwards on average by the closest approach (a filter without the bias
// would move it by about 0 on average), and more runs end too far than too
// near.
TEST(RangeBias, SphericalEkfUpdatesPushTheRangeOutwards) {
  double sum_updates = 0.0;
  int runs = 0, too_far = 0;
  for (std::uint64_t run = 0; run < 40; ++run) {
    const RunSeries series = Record("spherical_ekf", run);
    const auto& obstacle = series.samples.front();
    if (obstacle.empty()) continue;
    // The last sample of the obstacle track before its closest approach.
    const double t_closest = series.reference_time.front();
    const TrackSample* at = nullptr;
    for (const TrackSample& s : obstacle) {
      if (s.t <= t_closest) at = &s;
    }
    if (at == nullptr || !std::isfinite(at->range_by_updates)) continue;
    sum_updates += at->range_by_updates;
    too_far += at->range_error > 0.0;
    ++runs;
  }
  ASSERT_GE(runs, 30);
  EXPECT_GT(sum_updates / runs, 0.0);
  EXPECT_GT(too_far, runs / 2);
}

}  // namespace
}  // namespace avoidlab
