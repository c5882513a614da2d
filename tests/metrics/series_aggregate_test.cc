// The streamed per-step aggregates and their consistency verdict, fed by a
// synthetic linear-Gaussian estimator whose errors are drawn from its own
// covariance (consistent) or from 4x its covariance (claims P/4: flagged).

#include "avoidlab/metrics/series_aggregate.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

namespace avoidlab {
namespace {

// One run of `steps` steps of a static 3-state estimator with covariance P
// (and a 2-d innovation with covariance S); the true error covariance is
// `scale` times the claimed one.
RunSeries SyntheticRun(std::mt19937_64& rng, int steps, double dt,
                       double scale) {
  Eigen::Matrix3d P;
  P << 4.0, 1.0, 0.5, 1.0, 2.0, 0.3, 0.5, 0.3, 1.0;
  const Eigen::Matrix3d L = P.llt().matrixL();
  const Eigen::Matrix2d S = Eigen::Vector2d(0.5, 2.0).asDiagonal();
  std::normal_distribution<double> n01;
  RunSeries series;
  series.samples.resize(2);  // one obstacle and the destination
  series.reference_time = {steps * dt, steps * dt};
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d z(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d e = std::sqrt(scale) * (L * z);
    const Eigen::Vector2d nu(std::sqrt(scale * 0.5) * n01(rng),
                             std::sqrt(scale * 2.0) * n01(rng));
    TrackSample s;
    s.t = k * dt;
    s.closed_loop = true;
    s.error = e.norm();
    s.nees_inertial = e.dot(P.llt().solve(e));
    s.nees_native = s.nees_inertial;
    s.nis = nu.dot(S.llt().solve(nu));
    s.crlb_trace = P.trace();
    s.crlb_range_variance = P(0, 0);
    series.samples[0].push_back(s);
  }
  return series;
}

ConsistencySummary Study(double scale, int runs, std::uint64_t seed) {
  Config config;
  std::mt19937_64 rng(seed);
  SeriesAggregate aggregate(2, config);
  for (int r = 0; r < runs; ++r) {
    aggregate.Add(SyntheticRun(rng, 400, config.sim.dt, scale));
  }
  return aggregate.Consistency(0);
}

TEST(SeriesAggregate, ConsistentEstimatorIsInsideItsBandAtThePromisedRate) {
  const ConsistencySummary c = Study(1.0, 50, 7);
  ASSERT_EQ(c.steps, 400);
  // 400 independent steps: the in-band fraction is Binomial(400, 0.95)/400,
  // sd 0.011; 4 sd either side.
  EXPECT_NEAR(c.anees_in_band, 0.95, 4 * 0.011);
  EXPECT_NEAR(c.anees_native_in_band, 0.95, 4 * 0.011);
  EXPECT_NEAR(c.anis_in_band, 0.95, 4 * 0.011);
  EXPECT_NEAR(c.mean_anees, 3.0, 0.05);
  EXPECT_NEAR(c.mean_anis, 2.0, 0.05);
}

TEST(SeriesAggregate, CovarianceFourTimesTooSmallIsFlagged) {
  const ConsistencySummary c = Study(4.0, 50, 7);
  EXPECT_LT(c.anees_in_band, 0.01);
  EXPECT_LT(c.anis_in_band, 0.01);
  EXPECT_NEAR(c.mean_anees, 12.0, 0.3);
}

TEST(SeriesAggregate, CellsCountRunsAndRmse) {
  Config config;
  SeriesAggregate aggregate(2, config);
  RunSeries a, b;
  a.samples.resize(2);
  b.samples.resize(2);
  a.reference_time = b.reference_time = {1.0, 1.0};
  TrackSample s;
  s.t = 0.0;
  s.error = 3.0;
  a.samples[0].push_back(s);
  s.error = 4.0;
  b.samples[0].push_back(s);
  aggregate.Add(a);
  aggregate.Add(b);
  const SeriesCell& cell = aggregate.by_time(0)[0];
  EXPECT_EQ(cell.runs, 2);
  EXPECT_DOUBLE_EQ(cell.Rmse(), std::sqrt((9.0 + 16.0) / 2.0));
  // tgo = 1 s lands in bin 2 (0.5 s bins), one sample per run.
  EXPECT_EQ(aggregate.by_tgo(0)[2].runs, 2);
  EXPECT_TRUE(std::isnan(cell.Anees()));  // no NEES given
}

TEST(SeriesAggregate, OneSamplePerRunInEachTimeToGoBin) {
  Config config;
  std::mt19937_64 rng(3);
  SeriesAggregate aggregate(2, config);
  for (int r = 0; r < 10; ++r) aggregate.Add(SyntheticRun(rng, 400, 0.02, 1.0));
  // 8 s of samples at 0.02 s: 25 samples per 0.5 s bin, one counted per run.
  for (int bin = 0; bin < 16; ++bin) {
    EXPECT_EQ(aggregate.by_tgo(0)[bin].runs, 10) << "bin " << bin;
  }
}

}  // namespace
}  // namespace avoidlab

namespace avoidlab {
namespace {

// The time-to-go cells keep each run's signed relative range error for its
// quantiles; the per-step cells keep none.
TEST(SeriesAggregate, TimeToGoCellsGiveRangeErrorQuantiles) {
  Config config;
  SeriesAggregate aggregate(2, config);
  for (int run = 0; run < 5; ++run) {
    RunSeries series;
    series.samples.resize(2);
    series.reference_time = {10.0, 10.0};
    TrackSample s;
    s.t = 10.0 - 0.25;  // the centre of the first 0.5 s bin
    s.error = 1.0;
    s.range_error_rel = 0.1 * run;  // 0, 0.1, ..., 0.4
    series.samples[0].push_back(s);
    aggregate.Add(series);
  }
  const SeriesCell& bin = aggregate.by_tgo(0)[0];
  ASSERT_EQ(bin.runs, 5);
  EXPECT_DOUBLE_EQ(bin.RangeErrorRelQuantile(0.5), 0.2);
  EXPECT_DOUBLE_EQ(bin.RangeErrorRelQuantile(0.25), 0.1);
  EXPECT_DOUBLE_EQ(bin.RangeErrorRelQuantile(0.75), 0.3);
  EXPECT_NEAR(bin.RangeErrorRelQuantile(0.9), 0.36, 1e-15);  // interpolated
  const auto step =
      static_cast<std::size_t>(std::llround(9.75 / config.sim.dt));
  EXPECT_TRUE(aggregate.by_time(0)[step].range_error_rel_values.empty());
  EXPECT_TRUE(std::isnan(aggregate.by_tgo(0)[1].RangeErrorRelQuantile(0.5)));
}

// Per time-to-go bin, each run's error / sqrt(trace CRLB): 10 runs at
// 0.5..0.95 and one planted at 1000x. The median stays with the ten, the
// count above 10x finds the one; NEES coverage counts the runs inside the
// chi-square(3) 95 % interval [0.216, 9.35].
TEST(SeriesAggregate, TimeToGoCellsGiveBoundRatiosAndNeesCoverage) {
  Config config;
  SeriesAggregate aggregate(2, config);
  for (int run = 0; run < 11; ++run) {
    RunSeries series;
    series.samples.resize(2);
    series.reference_time = {10.0, 10.0};
    TrackSample s;
    s.t = 10.0 - 0.25;
    s.closed_loop = true;
    s.crlb_trace = 4.0;  // sqrt: 2 m
    s.crlb_bearings_only_trace = run < 5 ? 9.0 : kNaN;
    s.error = run < 10 ? 2.0 * (0.5 + 0.05 * run) : 2000.0;
    s.nees_inertial = run < 8 ? 3.0 : (run == 8 ? 0.1 : 20.0);
    series.samples[0].push_back(s);
    aggregate.Add(series);
  }
  const SeriesCell& bin = aggregate.by_tgo(0)[0];
  ASSERT_EQ(bin.bound_ratio_values.size(), 11u);
  EXPECT_NEAR(bin.BoundRatioQuantile(0.5), 0.75, 1e-12);
  EXPECT_EQ(bin.BoundRatiosAbove(10.0), 1);
  EXPECT_NEAR(bin.NeesCoverage(), 8.0 / 11.0, 1e-12);
  EXPECT_DOUBLE_EQ(bin.RootMeanBearingsOnlyBound(), 3.0);
  const ConsistencySummary c = aggregate.Consistency(0);
  EXPECT_NEAR(c.mean_nees_coverage, 8.0 / 11.0, 1e-12);
  EXPECT_NEAR(c.min_nees_coverage, 8.0 / 11.0, 1e-12);
}

}  // namespace
}  // namespace avoidlab
