#include "avoidlab/stats/paired_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace avoidlab {
namespace {

PairedCounts Counts(long long a, long long b, long long c, long long d) {
  PairedCounts counts;
  counts.both = a;
  counts.only_baseline = b;
  counts.only_variant = c;
  counts.neither = d;
  return counts;
}

TEST(PairedStatistics, CountPairsClassifiesEachRun) {
  const std::vector<bool> baseline = {true, true, false, false, true, false};
  const std::vector<bool> variant = {true, false, true, false, true, true};
  const PairedCounts counts = CountPairs(baseline, variant);
  EXPECT_EQ(counts.both, 2);
  EXPECT_EQ(counts.only_baseline, 1);
  EXPECT_EQ(counts.only_variant, 2);
  EXPECT_EQ(counts.neither, 1);
  EXPECT_EQ(counts.n(), 6);
  EXPECT_EQ(CountPairs({}, {}).n(), 0);
}

TEST(PairedStatistics, CountPairsRejectsSizeMismatch) {
  EXPECT_THROW(CountPairs({true, false}, {true}), std::invalid_argument);
}

// Altman, Machin, Bryant & Gardner, Statistics with Confidence (2000),
// Table 6.2: 14 both, 5 only the first, 0 only the second, 22 neither (the
// first is our variant). Reference interval 0.01148324 to 0.22649268, as an
// independent R implementation of Newcombe's method 10 prints for it. Plain
// phi would give 0.0222 to 0.2168: this pins the n/2 shrinkage of ad - bc.
TEST(PairedStatistics, NewcombeMatchesAltmanTable6_2) {
  const PairedDifference d = NewcombePairedDifference(Counts(14, 0, 5, 22));
  EXPECT_NEAR(d.difference, 5.0 / 41.0, 1e-15);
  EXPECT_NEAR(d.lo, 0.01148324, 1e-8);
  EXPECT_NEAR(d.hi, 0.22649268, 1e-8);
}

// a=3, b=1, c=4, d=2, n=10: p_variant = 0.7, p_baseline = 0.4, theta = 0.3.
// ad - bc = 2 <= n/2, so phi = 0 (plain square-and-add). z^2 = 3.841459.
// Wilson, k=7: denom = 1 + z^2/10 = 1.384146,
//   centre = (0.7 + 0.192073)/1.384146 = 0.644493,
//   half = z sqrt(0.021 + 0.009604)/1.384146 = 0.247715 -> (0.396778, 0.892209)
// Wilson, k=4: centre = (0.4 + 0.192073)/1.384146 = 0.427755,
//   half = z sqrt(0.024 + 0.009604)/1.384146 = 0.259573 -> (0.168182, 0.687328)
// delta = sqrt(0.303222^2 + 0.287328^2) = sqrt(0.174502) = 0.417732
// eps   = sqrt(0.192209^2 + 0.231818^2) = sqrt(0.090685) = 0.301139
// Interval: (0.3 - 0.417732, 0.3 + 0.301139) = (-0.117732, 0.601139).
TEST(PairedStatistics, NewcombeMatchesHandComputedCase) {
  const PairedDifference d = NewcombePairedDifference(Counts(3, 1, 4, 2));
  EXPECT_NEAR(d.difference, 0.3, 1e-15);
  EXPECT_NEAR(d.lo, -0.117732, 2e-6);
  EXPECT_NEAR(d.hi, 0.601139, 2e-6);
}

// Every table with n <= 12: the interval contains theta, lies in [-1, 1],
// and swapping baseline and variant negates it.
TEST(PairedStatistics, NewcombePropertiesOnAllSmallTables) {
  for (int n = 1; n <= 12; ++n) {
    for (int a = 0; a <= n; ++a) {
      for (int b = 0; a + b <= n; ++b) {
        for (int c = 0; a + b + c <= n; ++c) {
          const int d = n - a - b - c;
          const PairedDifference x =
              NewcombePairedDifference(Counts(a, b, c, d));
          const PairedDifference y =
              NewcombePairedDifference(Counts(a, c, b, d));
          SCOPED_TRACE(testing::Message()
                       << a << " " << b << " " << c << " " << d);
          EXPECT_DOUBLE_EQ(x.difference, static_cast<double>(c - b) / n);
          EXPECT_LE(x.lo, x.difference);
          EXPECT_GE(x.hi, x.difference);
          EXPECT_GE(x.lo, -1.0);
          EXPECT_LE(x.hi, 1.0);
          EXPECT_EQ(y.difference, -x.difference);
          EXPECT_EQ(y.lo, -x.hi);
          EXPECT_EQ(y.hi, -x.lo);
        }
      }
    }
  }
}

TEST(PairedStatistics, NewcombeNarrowsWithN) {
  double previous_width = 2.0;
  for (long long scale : {1, 4, 16, 64, 256}) {
    const PairedDifference d = NewcombePairedDifference(
        Counts(30 * scale, 5 * scale, 9 * scale, 6 * scale));
    EXPECT_NEAR(d.difference, 4.0 / 50.0, 1e-15);
    const double width = d.hi - d.lo;
    EXPECT_LT(width, previous_width) << scale;
    previous_width = width;
  }
}

// No discordant pairs: theta = 0 and the interval contains 0.
TEST(PairedStatistics, NewcombeWithoutDiscordantPairsContainsZero) {
  for (const PairedCounts& counts : {Counts(10, 0, 0, 5), Counts(20, 0, 0, 0),
                                     Counts(0, 0, 0, 20), Counts(1, 0, 0, 0)}) {
    const PairedDifference d = NewcombePairedDifference(counts);
    EXPECT_EQ(d.difference, 0.0);
    EXPECT_LT(d.lo, 0.0);
    EXPECT_GT(d.hi, 0.0);
  }
}

TEST(PairedStatistics, NewcombeRejectsBadInput) {
  EXPECT_THROW(NewcombePairedDifference(Counts(0, 0, 0, 0)),
               std::invalid_argument);
  EXPECT_THROW(NewcombePairedDifference(Counts(3, -1, 2, 2)),
               std::invalid_argument);
  EXPECT_THROW(NewcombePairedDifference(Counts(3, 1, 2, 2), 0.0),
               std::invalid_argument);
}

// Sorted: 0.005*4 = 0.02, 0.01*3 = 0.03, 0.03*2 = 0.06, 0.04*1 = 0.04 -> 0.06
// by the running maximum.
TEST(PairedStatistics, HolmHandComputedExample) {
  const std::vector<double> adjusted = HolmAdjust({0.01, 0.04, 0.03, 0.005});
  const std::vector<double> expected = {0.03, 0.06, 0.06, 0.02};
  ASSERT_EQ(adjusted.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_NEAR(adjusted[i], expected[i], 1e-15) << i;
  }
}

// Adjusted values keep the order of the raw ones and are never smaller.
TEST(PairedStatistics, HolmIsMonotoneAndNotBelowRaw) {
  const std::vector<double> p = {0.2, 0.001, 0.04, 0.04, 0.5, 0.013, 0.3};
  const std::vector<double> adjusted = HolmAdjust(p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(adjusted[i], p[i]);
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (p[i] <= p[j]) {
        EXPECT_LE(adjusted[i], adjusted[j]) << i << " " << j;
      }
    }
  }
}

TEST(PairedStatistics, HolmCapsAtOneAndHandlesEdges) {
  const std::vector<double> adjusted = HolmAdjust({0.4, 0.6, 0.9});
  EXPECT_DOUBLE_EQ(adjusted[0], 1.0);  // 0.4*3 = 1.2 -> 1
  EXPECT_DOUBLE_EQ(adjusted[1], 1.0);
  EXPECT_DOUBLE_EQ(adjusted[2], 1.0);
  EXPECT_TRUE(HolmAdjust({}).empty());
  EXPECT_EQ(HolmAdjust({0.02}), std::vector<double>{0.02});
  EXPECT_THROW(HolmAdjust({0.1, 1.5}), std::invalid_argument);
  EXPECT_THROW(HolmAdjust({-0.1}), std::invalid_argument);
  EXPECT_THROW(HolmAdjust({std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace avoidlab
