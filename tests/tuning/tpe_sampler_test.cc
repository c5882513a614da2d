// The tree-structured Parzen estimator: its densities against hand-computed
// bandwidths and weights, its draws against its density, and its search
// against uniform random points on the same budget.

#include "avoidlab/tuning/tpe_sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace avoidlab {
namespace {

TEST(ParzenMixture, BandwidthsAreTheNeighbourGaps) {
  // Centres 0.2, 0.9 and the prior at 0.5; sorted 0.2, 0.5, 0.9. The outer
  // centres take their inner gap (0.3, 0.4), the floor is 1 / min(100, 4).
  const std::vector<double> x = {0.2, 0.9};
  const ParzenMixture m = ParzenMixture::Fit(x);
  ASSERT_EQ(m.centres(), (std::vector<double>{0.2, 0.9, 0.5}));
  EXPECT_NEAR(m.bandwidths()[0], 0.3, 1e-15);
  EXPECT_NEAR(m.bandwidths()[1], 0.4, 1e-15);
  EXPECT_EQ(m.bandwidths()[2], 1.0);  // the prior's
  for (double w : m.weights()) EXPECT_DOUBLE_EQ(w, 1.0 / 3.0);
}

TEST(ParzenMixture, BandwidthsAreClippedBelow) {
  // 0.5, the prior's 0.5 and 0.51: gaps 0 and 0.01, raised to 1 / 4.
  const std::vector<double> x = {0.5, 0.51};
  const ParzenMixture m = ParzenMixture::Fit(x);
  EXPECT_EQ(m.bandwidths()[0], 0.25);
  EXPECT_EQ(m.bandwidths()[1], 0.25);
}

TEST(ParzenMixture, AGivenBandwidthIsEveryObservationsClippedBelow) {
  const std::vector<double> x = {0.1, 0.4, 0.8};
  EXPECT_EQ(ParzenMixture::Fit(x, 0.3).bandwidths(),
            (std::vector<double>{0.3, 0.3, 0.3, 1.0}));
  EXPECT_EQ(ParzenMixture::Fit(x, 0.1).bandwidths(),
            (std::vector<double>{0.2, 0.2, 0.2, 1.0}));  // 1 / min(100, 5)
}

TEST(ParzenMixture, OlderObservationsWeighLessPastTwentyFive) {
  std::vector<double> x(30);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.01 * double(i + 1);
  const ParzenMixture m = ParzenMixture::Fit(x);
  const std::vector<double>& w = m.weights();
  ASSERT_EQ(w.size(), 31u);
  // A ramp from 1/30 to 1 over the 5 oldest, 1 for the 25 newest and the
  // prior, normalised.
  EXPECT_NEAR(w[0] / w[29], 1.0 / 30.0, 1e-14);
  EXPECT_NEAR(w[4], w[29], 1e-15);
  EXPECT_LT(w[1], w[2]);
  EXPECT_NEAR(w[30], w[29], 1e-15);
  double sum = 0.0;
  for (double wi : w) sum += wi;
  EXPECT_NEAR(sum, 1.0, 1e-14);
}

TEST(ParzenMixture, DensityIntegratesToOneOnTheBox) {
  const std::vector<double> x = {0.0, 0.03, 0.05, 0.6, 1.0};
  const ParzenMixture m = ParzenMixture::Fit(x);
  const int n = 200000;
  double sum = 0.0;  // the midpoint rule
  for (int i = 0; i < n; ++i) {
    sum += std::exp(m.LogDensity((i + 0.5) / n)) / n;
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
}

TEST(ParzenMixture, DrawsFollowTheDensity) {
  const std::vector<double> x = {0.1, 0.12, 0.7};
  const ParzenMixture m = ParzenMixture::Fit(x);
  std::mt19937_64 random(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int draws = 40000;
  int below = 0;
  for (int i = 0; i < draws; ++i) {
    const double s = m.Sample(u(random), u(random));
    ASSERT_GE(s, 0.0);
    ASSERT_LE(s, 1.0);
    below += s < 0.25;
  }
  double p = 0.0;
  const int n = 25000;
  for (int i = 0; i < n; ++i)
    p += std::exp(m.LogDensity(0.25 * (i + 0.5) / n)) * 0.25 / n;
  const double share = static_cast<double>(below) / draws;
  EXPECT_NEAR(share, p, 4.0 * std::sqrt(p * (1 - p) / draws));
}

TEST(Tpe, GoodSetIsATenthUpToTwentyFive) {
  EXPECT_EQ(TpeGoodCount(1), 1);
  EXPECT_EQ(TpeGoodCount(10), 1);
  EXPECT_EQ(TpeGoodCount(11), 2);
  EXPECT_EQ(TpeGoodCount(200), 20);
  EXPECT_EQ(TpeGoodCount(250), 25);
  EXPECT_EQ(TpeGoodCount(100000), 25);
}

double Sphere(const std::vector<double>& x) {
  double f = 0.0;
  for (double xi : x) f += (xi - 0.3) * (xi - 0.3);
  return f;
}

// The best value of `budget` evaluations from the start point 0.9^4.
double BestOf(bool tpe, long long budget, unsigned long seed,
              bool multivariate = false) {
  double best = HUGE_VAL;
  const UnitBoxFunction f = [&](const std::vector<double>& x, bool&) {
    const double v = Sphere(x);
    best = std::min(best, v);
    return v;
  };
  TpeSettings settings;
  settings.multivariate = multivariate;
  if (!tpe) settings.startup = 1000000;  // every point uniform
  MinimiseByTpe(settings, budget, seed, std::vector<double>(4, 0.9), f);
  return best;
}

TEST(Tpe, BeatsUniformPointsOnTheSameBudget) {
  // Over 5 seeds, 100 evaluations each: the model's proposals end far
  // closer to the minimum than uniform points do.
  double tpe = 0.0, joint = 0.0, uniform = 0.0;
  for (unsigned long seed = 1; seed <= 5; ++seed) {
    tpe += BestOf(true, 100, seed);
    joint += BestOf(true, 100, seed, true);
    uniform += BestOf(false, 100, seed);
  }
  EXPECT_LT(tpe, 0.25 * uniform) << tpe << " vs " << uniform;
  EXPECT_LT(joint, 0.25 * uniform) << joint << " vs " << uniform;
}

TEST(Tpe, StartsAtTheStartThenUniformThenTheModel) {
  std::vector<std::vector<double>> asked;
  const UnitBoxFunction f = [&](const std::vector<double>& x, bool&) {
    asked.push_back(x);
    return Sphere(x);
  };
  TpeSettings settings;
  settings.startup = 5;
  EXPECT_FALSE(MinimiseByTpe(settings, 12, 7, {0.9, 0.9, 0.9, 0.9}, f));
  ASSERT_EQ(asked.size(), 12u);
  EXPECT_EQ(asked[0], (std::vector<double>{0.9, 0.9, 0.9, 0.9}));
  // The uniform points are the generator's, 53 bits each, centred.
  std::mt19937_64 random(7);
  for (int k = 1; k < 5; ++k) {
    for (double xi : asked[static_cast<std::size_t>(k)]) {
      EXPECT_EQ(xi, (static_cast<double>(random() >> 11) + 0.5) * 0x1.0p-53);
    }
  }
  for (const auto& x : asked) {
    for (double xi : x) {
      EXPECT_GT(xi, 0.0 - 1e-300);
      EXPECT_LE(xi, 1.0);
    }
  }
}

TEST(Tpe, StopsWhenAsked) {
  int calls = 0;
  const UnitBoxFunction f = [&](const std::vector<double>& x, bool& stop) {
    stop = ++calls == 3;
    return Sphere(x);
  };
  EXPECT_TRUE(MinimiseByTpe({}, 100, 1, {0.5, 0.5}, f));
  EXPECT_EQ(calls, 3);
}

TEST(Tpe, NotANumberRanksLast) {
  // Every value NaN but one: the proposals still lie in the box and the
  // search goes on.
  int calls = 0;
  const UnitBoxFunction f = [&](const std::vector<double>& x, bool&) {
    ++calls;
    return x[0] < 0.5 ? Sphere(x) : std::nan("");
  };
  MinimiseByTpe({}, 40, 2, {0.2, 0.2}, f);
  EXPECT_EQ(calls, 40);
}

}  // namespace
}  // namespace avoidlab
