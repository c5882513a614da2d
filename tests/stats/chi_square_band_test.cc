#include "avoidlab/stats/chi_square_band.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace avoidlab {
namespace {

// Standard chi-square table (2.5 % and 97.5 % points), checked to half a unit
// in the table's last digit.
TEST(ChiSquareQuantile, MatchesTable) {
  struct Row {
    double dof, q025, q975, tol025, tol975;
  };
  const Row rows[] = {{1, 0.000982, 5.024, 5e-7, 5e-4},
                      {2, 0.0506, 7.378, 5e-5, 5e-4},
                      {3, 0.216, 9.348, 5e-4, 5e-4},
                      {10, 3.247, 20.483, 5e-4, 5e-4},
                      {100, 74.222, 129.561, 5e-4, 5e-4}};
  for (const Row& r : rows) {
    EXPECT_NEAR(ChiSquareQuantile(r.dof, 0.025), r.q025, r.tol025) << r.dof;
    EXPECT_NEAR(ChiSquareQuantile(r.dof, 0.975), r.q975, r.tol975) << r.dof;
  }
}

// Closed forms: chi2(1) is a squared standard normal, chi2(2) is exponential
// with mean 2, so q(p) = -2 ln(1 - p).
TEST(ChiSquareQuantile, MatchesClosedForms) {
  const double z975 = 1.959963984540054;
  EXPECT_NEAR(ChiSquareQuantile(1, 0.95), z975 * z975, 1e-12);
  for (double p : {0.01, 0.025, 0.5, 0.975, 0.999}) {
    EXPECT_NEAR(ChiSquareQuantile(2, p), -2.0 * std::log1p(-p), 1e-12) << p;
  }
  EXPECT_EQ(ChiSquareQuantile(4, 0.0), 0.0);
}

TEST(ChiSquareQuantile, RejectsBadArguments) {
  EXPECT_THROW(ChiSquareQuantile(0, 0.5), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(-1, 0.5), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(3, 1.0), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(3, -0.1), std::invalid_argument);
  EXPECT_THROW(ChiSquareQuantile(3, std::nan("")), std::invalid_argument);
}

// Equal to 1e-12 relative: the band's probabilities come from 1 - confidence,
// which differs from 0.025 in the last bits.
void ExpectClose(double actual, double expected) {
  EXPECT_NEAR(actual, expected, 1e-12 * std::abs(expected));
}

// One sample: the band is the dof quantiles themselves.
TEST(ChiSquareBand, SingleSampleIsDofQuantiles) {
  for (int dof : {1, 2, 3, 6, 10}) {
    SCOPED_TRACE(dof);
    const ChiSquareBand band = AverageChiSquareBand(dof, 1);
    ExpectClose(band.lo, ChiSquareQuantile(dof, 0.025));
    ExpectClose(band.hi, ChiSquareQuantile(dof, 0.975));
  }
  const ChiSquareBand band99 = AverageChiSquareBand(3, 1, 0.99);
  ExpectClose(band99.lo, ChiSquareQuantile(3, 0.005));
  ExpectClose(band99.hi, ChiSquareQuantile(3, 0.995));
}

// dof 3, 100 runs: chi2(300) quantiles / 100. Reference 253.912 and 349.874
// from an independent bisection of the regularized lower incomplete gamma
// series (Wilson-Hilferty gives 253.909 and 349.877).
TEST(ChiSquareBand, Anees100RunsOfDof3) {
  const ChiSquareBand band = AverageChiSquareBand(3, 100);
  EXPECT_NEAR(band.lo, 2.53912, 1e-5);
  EXPECT_NEAR(band.hi, 3.49874, 1e-5);
  ExpectClose(band.lo, ChiSquareQuantile(300, 0.025) / 100.0);
  ExpectClose(band.hi, ChiSquareQuantile(300, 0.975) / 100.0);
}

TEST(ChiSquareBand, NarrowsWithSamplesAndContainsDof) {
  for (int dof : {1, 2, 3, 4, 6}) {
    double previous_width = std::numeric_limits<double>::infinity();
    for (long long samples :
         {1LL, 2LL, 5LL, 10LL, 50LL, 100LL, 1000LL, 100000LL}) {
      const ChiSquareBand band = AverageChiSquareBand(dof, samples);
      EXPECT_TRUE(band.Contains(dof)) << dof << " " << samples;
      EXPECT_LT(band.lo, band.hi);
      const double width = band.hi - band.lo;
      EXPECT_LT(width, previous_width) << dof << " " << samples;
      previous_width = width;
    }
  }
  // Higher confidence, wider band.
  const ChiSquareBand b95 = AverageChiSquareBand(3, 50, 0.95);
  const ChiSquareBand b99 = AverageChiSquareBand(3, 50, 0.99);
  EXPECT_LT(b99.lo, b95.lo);
  EXPECT_GT(b99.hi, b95.hi);
}

TEST(ChiSquareBand, ContainsIsClosed) {
  const ChiSquareBand band{1.0, 2.0};
  EXPECT_TRUE(band.Contains(1.0));
  EXPECT_TRUE(band.Contains(2.0));
  EXPECT_FALSE(band.Contains(0.999));
  EXPECT_FALSE(band.Contains(2.001));
  EXPECT_FALSE(band.Contains(std::nan("")));
}

TEST(ChiSquareBand, RejectsBadArguments) {
  EXPECT_THROW(AverageChiSquareBand(0, 10), std::invalid_argument);
  EXPECT_THROW(AverageChiSquareBand(3, 0), std::invalid_argument);
  EXPECT_THROW(AverageChiSquareBand(3, -5), std::invalid_argument);
  EXPECT_THROW(AverageChiSquareBand(3, 10, 0.0), std::invalid_argument);
  EXPECT_THROW(AverageChiSquareBand(3, 10, 1.0), std::invalid_argument);
  EXPECT_THROW(AverageChiSquareBand(3, 10, 1.5), std::invalid_argument);
}

// Fraction of `trials` ANEES values (each the mean over `runs` of the NEES of
// a 3-state error with std `error_std` against a claimed unit covariance)
// inside the 95 % band.
double FractionInsideBand(double error_std, int trials, int runs,
                          unsigned long long seed) {
  constexpr int kDof = 3;
  const ChiSquareBand band = AverageChiSquareBand(kDof, runs);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, error_std);
  int inside = 0;
  for (int t = 0; t < trials; ++t) {
    double nees_sum = 0.0;
    for (int r = 0; r < runs; ++r) {
      for (int k = 0; k < kDof; ++k) {
        const double e = normal(rng);
        nees_sum += e * e;
      }
    }
    if (band.Contains(nees_sum / runs)) ++inside;
  }
  return static_cast<double>(inside) / trials;
}

// Consistent filter: the coverage is 0.95 within 3 binomial sigma.
TEST(ChiSquareBand, MonteCarloCoverageOfConsistentFilter) {
  constexpr int kTrials = 2000;
  const double sigma = std::sqrt(0.95 * 0.05 / kTrials);
  const double fraction = FractionInsideBand(1.0, kTrials, 100, 20240611);
  EXPECT_NEAR(fraction, 0.95, 3.0 * sigma);
}

// Pessimistic filter (covariance 4x too large: NEES / 4) and optimistic
// filter (errors twice the claimed sigma: NEES x 4) are flagged.
TEST(ChiSquareBand, MonteCarloFlagsInconsistentFilters) {
  constexpr int kTrials = 2000;
  EXPECT_LT(FractionInsideBand(0.5, kTrials, 100, 7), 0.01);
  EXPECT_LT(FractionInsideBand(2.0, kTrials, 100, 11), 0.01);
}

}  // namespace
}  // namespace avoidlab
