// The particle filter's vectorised kernel (particle_bearing_kernel.h): its
// e^x and atan2 against <cmath>, the per-particle bearing terms against the
// bearing model's own formulas, and every sum over the particles equal bit
// for bit to the same sum written out in its declared order (particle i in
// partial sum i mod 4, added as (s0 + s1) + (s2 + s3)), whatever vector
// width the CPU ran.

#include "avoidlab/estimators/particle_bearing_kernel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/random_streams.h"

namespace avoidlab {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

TEST(KernelExp, WithinFourUlpOfTheLibraryOverItsRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x_of(-708.0, 709.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = i < 2000 ? -1.0 + i * 1e-3 : x_of(rng);
    const double expected = std::exp(x);
    worst = std::max(worst, std::abs(KernelExp(x) - expected) / expected);
  }
  EXPECT_LT(worst, 4.0 * kEpsilon);
  EXPECT_EQ(KernelExp(0.0), 1.0);
  // Below e^-708 the result would be subnormal: 0 instead.
  EXPECT_EQ(KernelExp(-709.0), 0.0);
  EXPECT_EQ(KernelExp(-1e300), 0.0);
  EXPECT_TRUE(std::isnan(KernelExp(std::nan(""))));
}

TEST(KernelAtan2, WithinFourUlpOfTheLibraryInEveryQuadrant) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> normal;
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    // Magnitudes from 1e-6 to 1e6, so every octant and ratio is seen.
    const double y = normal(rng) * std::pow(10.0, 3.0 * normal(rng));
    const double x = normal(rng) * std::pow(10.0, 3.0 * normal(rng));
    const double expected = std::atan2(y, x);
    worst = std::max(
        worst, std::abs(KernelAtan2(y, x) - expected) / std::abs(expected));
  }
  EXPECT_LT(worst, 4.0 * kEpsilon);
  // The axes and the diagonals.
  EXPECT_EQ(KernelAtan2(0.0, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(KernelAtan2(1.0, 0.0), kPi / 2.0);
  EXPECT_DOUBLE_EQ(KernelAtan2(-1.0, 0.0), -kPi / 2.0);
  EXPECT_DOUBLE_EQ(KernelAtan2(0.0, -1.0), kPi);
  EXPECT_DOUBLE_EQ(KernelAtan2(-0.0, -1.0), -kPi);
  EXPECT_DOUBLE_EQ(KernelAtan2(1.0, 1.0), kPi / 4.0);
  EXPECT_DOUBLE_EQ(KernelAtan2(-1.0, -1.0), -3.0 * kPi / 4.0);
  EXPECT_TRUE(std::signbit(KernelAtan2(-0.0, 1.0)));
  EXPECT_EQ(KernelAtan2(0.0, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(KernelAtan2(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(KernelAtan2(1.0, std::nan(""))));
}

TEST(KernelLog, WithinFourUlpOfTheLibrary) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> exponent_of(-1000.0, 1000.0);
  double worst_absolute = 0.0, worst_relative = 0.0;
  for (int i = 0; i < 200000; ++i) {
    // Near 1 (where ln x is small) and over the whole normal range.
    const double x = i % 2 == 0 ? 1.0 + (i - 100000) * 1e-6
                                : std::pow(2.0, exponent_of(rng));
    const double expected = std::log(x);
    const double error = std::abs(KernelLog(x) - expected);
    worst_absolute = std::max(worst_absolute, error);
    if (expected != 0.0) {
      worst_relative = std::max(worst_relative, error / std::abs(expected));
    }
  }
  EXPECT_LT(worst_relative, 4.0 * kEpsilon);
  EXPECT_LT(worst_absolute, 1e-12);
  EXPECT_EQ(KernelLog(1.0), 0.0);
  EXPECT_DOUBLE_EQ(KernelLog(0.5), -std::numbers::ln2);
}

TEST(KernelCos2Pi, WithinFourUlpOfTheLibraryOverATurn) {
  double worst = 0.0;
  for (int i = 0; i <= 400000; ++i) {
    const double u = i / 400000.0;
    worst =
        std::max(worst, std::abs(KernelCos2Pi(u) - std::cos(2.0 * kPi * u)));
  }
  // Absolute: near the zeros of the cosine the library's own argument 2 pi u
  // is rounded, the kernel's folded turn is not.
  EXPECT_LT(worst, 4.0 * kEpsilon);
  EXPECT_EQ(KernelCos2Pi(0.0), 1.0);
  EXPECT_EQ(KernelCos2Pi(0.5), -1.0);
  EXPECT_EQ(KernelCos2Pi(1.0), 1.0);
  EXPECT_EQ(KernelCos2Pi(0.25), 0.0);
}

TEST(BoxMullerNormals, MatchTheStreamsNormalsToRounding) {
  const RandomStreams streams(5, 6);
  const StepDraws draws = streams.Step(Stream::kEstimator, 1, 3);
  constexpr std::size_t kCount = 3000;
  std::vector<double> uniforms(2 * kCount), normals(kCount);
  // Normals 1 .. kCount: uniforms 2 .. 2 kCount + 1.
  draws.Uniforms(2, 2 * kCount, uniforms.data());
  BoxMullerNormals(uniforms.data(), kCount, normals.data());
  for (std::size_t k = 0; k < kCount; ++k) {
    const double expected = draws.Normal(1 + k);
    ASSERT_NEAR(normals[k], expected,
                8.0 * kEpsilon * (1.0 + std::abs(expected)))
        << k;
  }
}

// Particles around a line of sight, some beyond +-pi in azimuth from it and
// some nearer than min_range, as columns.
struct Cloud {
  explicit Cloud(std::size_t n) : x(n), y(n), z(n), w(n) {
    std::mt19937_64 rng(n);
    std::normal_distribution<double> normal;
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double spread = i % 7 == 0 ? 400.0 : 30.0;
      x[i] = -250.0 + spread * normal(rng);
      y[i] = 10.0 + spread * normal(rng);
      z[i] = 5.0 + 0.3 * spread * normal(rng);
      w[i] = std::exp(normal(rng));
      sum += w[i];
    }
    for (double& v : w) v /= sum;
  }
  ParticleColumns columns() const {
    return {x.data(), y.data(), z.data(), x.size()};
  }
  std::vector<double> x, y, z, w;
};

struct Terms {
  explicit Terms(std::size_t n) : a(n), e(n), q(n), g(n) {}
  BearingLikelihoodOutput out() {
    return {a.data(), e.data(), q.data(), g.data()};
  }
  std::vector<double> a, e, q, g;
};

// The measured bearing is near azimuth pi, so the errors wrap.
const Bearing kMeasured{3.1, 0.02};
const Eigen::Vector3d kUav(1.0, -2.0, 3.0);
constexpr double kM0 = 1.5, kDelta = 0.99, kWidthOfView = 1.2, kMinRange = 5.0;

RangeDependentSigma Sigma() {
  return {kM0 * kWidthOfView / 300.0, std::log(kDelta), kMinRange};
}

TEST(BearingLikelihoodTerms, MatchTheBearingModelPerParticle) {
  const Cloud cloud(1001);
  Terms terms(1001);
  BearingLikelihoodTerms(cloud.columns(), kUav, kMeasured, Sigma(),
                         terms.out());
  const BearingModel model =
      BearingModel::RangeDependent(kM0, kDelta, kWidthOfView);
  for (std::size_t i = 0; i < cloud.x.size(); ++i) {
    const Eigen::Vector3d d =
        Eigen::Vector3d(cloud.x[i], cloud.y[i], cloud.z[i]) - kUav;
    const Eigen::Vector2d e =
        BearingModel::Innovation(kMeasured, model.Predict(d));    // eq 6b-6c
    const double s = model.Sigma(std::max(d.norm(), kMinRange));  // eq 28
    ASSERT_NEAR(terms.a[i], e(0), 1e-13) << i;
    ASSERT_NEAR(terms.e[i], e(1), 1e-13) << i;
    ASSERT_LE(std::abs(terms.a[i]), kPi);
    ASSERT_NEAR(terms.g[i] * s * s, 1.0, 1e-13) << i;
    const double q = -0.5 * e.squaredNorm() / (s * s);
    ASSERT_NEAR(terms.q[i], q, 1e-12 * std::abs(q) + 1e-12) << i;
  }
}

// The declared order of a sum over particles: f(i) into partial sum i mod
// 4, then (s0 + s1) + (s2 + s3).
template <class F>
double LaneOrderSum(std::size_t n, const F& f) {
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < n; ++i) s[i % 4] += f(i);
  return (s[0] + s[1]) + (s[2] + s[3]);
}

class KernelSums : public ::testing::TestWithParam<std::size_t> {};

TEST_P(KernelSums, EqualTheDeclaredOrderBitForBit) {
  const std::size_t n = GetParam();
  const Cloud cloud(n);
  Terms terms(n);
  BearingLikelihoodTerms(cloud.columns(), kUav, kMeasured, Sigma(),
                         terms.out());
  const Eigen::Vector2d nu(-3.05, 0.01);

  const BearingSpread spread = SpreadOfBearings(
      terms.a.data(), terms.e.data(), terms.q.data(), cloud.w.data(), nu, n);
  auto da = [&](std::size_t i) {
    const double raw = nu(0) - terms.a[i];
    return raw > kPi ? raw - 2.0 * kPi : (raw <= -kPi ? raw + 2.0 * kPi : raw);
  };
  auto de = [&](std::size_t i) { return nu(1) - terms.e[i]; };
  EXPECT_EQ(spread.spread(0, 0), LaneOrderSum(n, [&](std::size_t i) {
              return cloud.w[i] * da(i) * da(i);
            }));
  EXPECT_EQ(spread.spread(0, 1), LaneOrderSum(n, [&](std::size_t i) {
              return cloud.w[i] * da(i) * de(i);
            }));
  EXPECT_EQ(spread.spread(1, 0), spread.spread(0, 1));
  EXPECT_EQ(spread.spread(1, 1), LaneOrderSum(n, [&](std::size_t i) {
              return cloud.w[i] * de(i) * de(i);
            }));
  double peak = -std::numeric_limits<double>::infinity();
  for (double q : terms.q) peak = std::max(peak, q);
  EXPECT_EQ(spread.largest_exponent, peak);

  std::vector<double> w = cloud.w;
  const double sum = ScaleWeightsByLikelihood(terms.q.data(), terms.g.data(),
                                              peak, n, w.data());
  std::vector<double> expected(n);
  for (std::size_t i = 0; i < n; ++i) {
    expected[i] = cloud.w[i] * (terms.g[i] * KernelExp(terms.q[i] - peak));
    ASSERT_EQ(w[i], expected[i]) << i;
  }
  EXPECT_EQ(sum, LaneOrderSum(n, [&](std::size_t i) { return expected[i]; }));
  const double squares = NormalizeWeights(sum, n, w.data());
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(w[i], expected[i] / sum);
  EXPECT_EQ(squares,
            LaneOrderSum(n, [&](std::size_t i) { return w[i] * w[i]; }));

  Eigen::Vector3d mean;
  Eigen::Matrix3d covariance;
  WeightedMoments(cloud.columns(), w.data(), mean, covariance);
  const std::vector<double>* axis[3] = {&cloud.x, &cloud.y, &cloud.z};
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(mean(a), LaneOrderSum(n, [&](std::size_t i) {
                return w[i] * (*axis[a])[i];
              }));
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = a; b < 3; ++b) {
      EXPECT_EQ(covariance(a, b),
                LaneOrderSum(n,
                             [&](std::size_t i) {
                               return (w[i] * ((*axis[a])[i] - mean(a))) *
                                      ((*axis[b])[i] - mean(b));
                             }))
          << a << b;
      EXPECT_EQ(covariance(b, a), covariance(a, b));
    }
  }
}

// Whole blocks of four, partial last blocks, and fewer particles than a
// block.
INSTANTIATE_TEST_SUITE_P(Counts, KernelSums,
                         ::testing::Values(1, 3, 4, 5, 16, 1001));

}  // namespace
}  // namespace avoidlab
