// The range-parameterised EKF bank (rp_ekf): options, the initial spread
// and weights, one component against its Cartesian EKF bit for bit, the
// weights after every update, a two-component likelihood step written by
// hand, pruning, the mixture helpers (merge, distance, density), component
// failures and re-initialisation.

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "avoidlab/estimators/cartesian_ekf.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/gaussian_mixture.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using namespace testing_support;

RangeParameterisedEkfOptions Bank(int components, double ratio,
                                  double prune_weight = 1e-3) {
  RangeParameterisedEkfOptions o;
  o.components = components;
  o.interval_ratio = ratio;
  o.prune_weight = prune_weight;
  return o;
}

// 10 s straight, then a lateral weave switching every 2.5 s.
Eigen::Vector3d Weave(int k) {
  const double t = k * kDt;
  if (t < 10.0) return Eigen::Vector3d::Zero();
  return std::fmod(t - 10.0, 5.0) < 2.5 ? Eigen::Vector3d(0.0, 4.0, -2.0)
                                        : Eigen::Vector3d(0.0, -4.0, 2.0);
}

// P(lo < X < hi) for X ~ N(mean, sigma^2).
double NormalMass(double lo, double hi, double mean, double sigma) {
  auto cdf = [&](double x) {
    return 0.5 * std::erfc(-(x - mean) / (sigma * std::numbers::sqrt2));
  };
  return cdf(hi) - cdf(lo);
}

double LiveWeightSum(const RangeParameterisedEkf& bank) {
  double sum = 0.0;
  for (int i = 0; i < bank.slots(); ++i) {
    if (bank.live(i)) sum += bank.weight(i);
  }
  return sum;
}

// ---------------------------------------------------------------- options

TEST(RangeParameterisedEkfOptionsTest, DefaultsAreValidAndDescribed) {
  EXPECT_TRUE(RangeParameterisedEkfOptions().Validate().ok());
  EXPECT_TRUE(EstimatorOptions().Validate().ok());
  RangeParameterisedEkfOptions options;
  FieldCollector c;
  options.DescribeFields(c);
  EXPECT_EQ(c.all, (std::set<std::string>{"components", "interval_ratio",
                                          "prune_weight"}));
  EXPECT_EQ(c.tunable,
            (std::set<std::string>{"interval_ratio", "prune_weight"}));
}

TEST(RangeParameterisedEkfOptionsTest, OutOfRangeValuesNameTheKey) {
  struct Case {
    void (*set)(RangeParameterisedEkfOptions&);
    const char* key;
    const char* range;
  };
  const Case cases[] = {
      {[](RangeParameterisedEkfOptions& o) { o.components = 0; },
       "estimator.rp_ekf.components", "[1, 32]"},
      {[](RangeParameterisedEkfOptions& o) { o.components = 33; },
       "estimator.rp_ekf.components", "[1, 32]"},
      {[](RangeParameterisedEkfOptions& o) { o.interval_ratio = 1.0; },
       "estimator.rp_ekf.interval_ratio", "(1, 10]"},
      {[](RangeParameterisedEkfOptions& o) { o.prune_weight = 0.5; },
       "estimator.rp_ekf.prune_weight", "[0, 0.5)"},
  };
  for (const Case& c : cases) {
    RangeParameterisedEkfOptions options;
    c.set(options);
    const Status s = options.Validate();
    ASSERT_FALSE(s.ok()) << c.key;
    EXPECT_TRUE(Contains(s.reason(), c.key));
    EXPECT_TRUE(Contains(s.reason(), c.range)) << s.reason();
    EstimatorOptions all;
    all.Section<RangeParameterisedEkfOptions>() = options;
    EXPECT_TRUE(Contains(all.Validate().reason(), c.key));
  }
}

TEST(RangeParameterisedEkfTest, IsRegisteredWithBothSections) {
  const EstimatorRegistration* r = FindEstimator("rp_ekf");
  ASSERT_NE(r, nullptr);
  std::set<std::string> sections;
  for (const OptionsSection& s : r->sections) sections.insert(s.name);
  EXPECT_EQ(sections, (std::set<std::string>{"rp_ekf", "cartesian"}));
  EXPECT_FALSE(r->Reads(SharedBelief::kProcessNoise));
  EstimatorOptions options;
  options.Section<RangeParameterisedEkfOptions>().components = 5;
  const auto e = MakeEstimator("rp_ekf", options);
  const auto* bank = dynamic_cast<const RangeParameterisedEkf*>(e.get());
  ASSERT_NE(bank, nullptr);
  EXPECT_EQ(bank->slots(), 5);
  EXPECT_EQ(bank->name(), "rp_ekf");
}

// ---------------------------------------------------------- initial spread

TEST(RangeParameterisedEkfTest,
     InitializeSpreadsGeometricIntervalsAlongTheBearing) {
  EstimatorOptions options;
  options.a1 = 1.5;  // the belief's range sigma is sqrt(a1) e_R
  options.e_r_fraction = 0.4;
  const int n = 5;
  const double rho = 1.8;
  RangeParameterisedEkf bank(options, Bank(n, rho), {});
  UavState uav = StraightStart();
  uav.position = Eigen::Vector3d(10.0, -20.0, 5.0);
  const Bearing first{0.7, -0.2};
  const double g = 300.0;
  ASSERT_TRUE(bank.Initialize(uav, first, g).ok());
  const Eigen::Vector3d u = SphericalToCartesian<double>(
      Eigen::Vector3d(1.0, first.azimuth, first.elevation));
  const double c = 2.0 * (rho - 1.0) / (std::sqrt(12.0) * (rho + 1.0));
  EXPECT_DOUBLE_EQ(RangeParameterisedEkf::IntervalCoefficientOfVariation(rho),
                   c);
  double mass_sum = 0.0;
  std::vector<double> mass;
  for (int i = 0; i < n; ++i) {
    const double r = g * std::pow(rho, i - 0.5 * (n - 1));
    mass.push_back(NormalMass(r / std::sqrt(rho), r * std::sqrt(rho), g,
                              std::sqrt(1.5) * 0.4 * g));
    mass_sum += mass.back();
  }
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(bank.live(i));
    const double r = g * std::pow(rho, i - 0.5 * (n - 1));
    const NativeEstimate e = bank.component(i).Native();
    EXPECT_LT((e.x - (uav.position + r * u)).norm(), 1e-9 * r) << i;
    // Range sigma c r_i along the line of sight.
    EXPECT_NEAR(std::sqrt(u.dot(e.P * u)), c * r, 1e-9 * r) << i;
    EXPECT_NEAR(bank.weight(i), mass[i] / mass_sum, 1e-14) << i;
    mean += bank.weight(i) * e.x;
  }
  EXPECT_NEAR(LiveWeightSum(bank), 1.0, 1e-15);
  EXPECT_LT((bank.InertialPosition(uav) - mean).norm(), 1e-9 * g);
  EXPECT_TRUE(IsSpd(bank.Native().P));
  EXPECT_FALSE(bank.LastInnovation().valid);
}

// ------------------------------------------- one component = its component

TEST(RangeParameterisedEkfTest, OneComponentEqualsItsCartesianEkfBitForBit) {
  EstimatorOptions options;
  options.a1 = 1.3;
  options.m0 = 15.0;
  CartesianEkfOptions cartesian;
  cartesian.q_position = 0.02;
  cartesian.frame = CartesianFrame::kRelative;  // the bank's are inertial
  for (double rho : {1.5, 3.0}) {
    const RangeParameterisedEkfOptions one = Bank(1, rho);
    RangeParameterisedEkf bank(options, one, cartesian);
    CartesianEkf ekf(RangeParameterisedEkf::ComponentBeliefs(options, one),
                     RangeParameterisedEkf::ComponentOptions(cartesian));
    std::mt19937 rng(7);
    std::normal_distribution<double> normal;
    const Eigen::Vector3d object(380.0, -45.0, 30.0);
    UavState uav;
    uav.velocity = Eigen::Vector3d(15.0, 1.0, 0.5);
    auto measure = [&] {
      return NoisyBearing(object - uav.position, normal, rng);
    };
    const Bearing first = measure();
    ASSERT_TRUE(bank.Initialize(uav, first, 300.0).ok());
    ASSERT_TRUE(ekf.Initialize(uav, first, 300.0).ok());
    auto expect_equal = [&](int k) {
      EXPECT_EQ(bank.InertialPosition(uav), ekf.InertialPosition(uav)) << k;
      EXPECT_EQ(bank.InertialCovariance(uav), ekf.InertialCovariance(uav)) << k;
      EXPECT_EQ(bank.Native().x, ekf.Native().x) << k;
      EXPECT_EQ(bank.Native().P, ekf.Native().P) << k;
      EXPECT_EQ(bank.NativeOf(uav, object), ekf.NativeOf(uav, object)) << k;
      const Innovation& a = bank.LastInnovation();
      const Innovation& b = ekf.LastInnovation();
      EXPECT_EQ(a.nu, b.nu) << k;
      EXPECT_EQ(a.S, b.S) << k;
      EXPECT_EQ(a.valid, b.valid) << k;
      EXPECT_EQ(a.applied, b.applied) << k;
    };
    expect_equal(-1);
    for (int k = 0; k < 600; ++k) {
      const Eigen::Vector3d a = Weave(k);
      ASSERT_TRUE(bank.Predict({uav, a, kDt}).ok());
      ASSERT_TRUE(ekf.Predict({uav, a, kDt}).ok());
      uav = PropagateUav(uav, a, kDt);
      const Bearing z = measure();
      ASSERT_TRUE(bank.Update(uav, z).ok());
      ASSERT_TRUE(ekf.Update(uav, z).ok());
      ASSERT_EQ(bank.weight(0), 1.0);
      expect_equal(k);
      if (HasFailure()) break;
    }
  }
}

// ---------------------------------------------------------------- weights

TEST(RangeParameterisedEkfTest, WeightsSumToOneAndStayNonNegativeEveryUpdate) {
  for (int run = 0; run < 10; ++run) {
    std::mt19937 rng(300 + run);
    std::uniform_real_distribution<double> along(300.0, 500.0);
    std::uniform_real_distribution<double> offset(-40.0, 40.0);
    std::uniform_real_distribution<double> guess(0.5, 1.5);
    std::normal_distribution<double> normal;
    const Eigen::Vector3d object(along(rng), offset(rng), offset(rng));
    RangeParameterisedEkf bank({}, {}, {});
    UavState uav;
    uav.velocity = Eigen::Vector3d(15.0, 2.0, -1.0);
    auto measure = [&] {
      return NoisyBearing(object - uav.position, normal, rng);
    };
    ASSERT_TRUE(
        bank.Initialize(uav, measure(), guess(rng) * object.norm()).ok());
    int fewest = bank.live_components();
    for (int k = 0; k < 1000; ++k) {
      const Eigen::Vector3d a = Weave(k);
      ASSERT_TRUE(bank.Predict({uav, a, kDt}).ok());
      uav = PropagateUav(uav, a, kDt);
      ASSERT_TRUE(bank.Update(uav, measure()).ok()) << run << " " << k;
      ASSERT_NEAR(LiveWeightSum(bank), 1.0, 1e-12) << run << " " << k;
      for (int i = 0; i < bank.slots(); ++i) {
        ASSERT_GE(bank.weight(i), 0.0);
        if (!bank.live(i)) {
          ASSERT_EQ(bank.weight(i), 0.0);
        }
      }
      ASSERT_TRUE(IsSpd(bank.Native().P)) << run << " " << k;
      fewest = std::min(fewest, bank.live_components());
    }
    // Pruning and merging thin the bank out once the weave gives parallax.
    EXPECT_LT(fewest, bank.slots()) << run;
  }
}

// Two components with known weights: one update multiplies each weight by
// the Gaussian density of its own innovation, written here.
TEST(RangeParameterisedEkfTest, TwoComponentLikelihoodStepByHand) {
  const Eigen::Vector3d object(250.0, 60.0, -20.0);
  RangeParameterisedEkf bank({}, Bank(2, 2.0, 0.0), {});
  UavState uav = StraightStart();
  ASSERT_TRUE(bank.Initialize(uav, TrueBearing(object, uav), 300.0).ok());
  // Lateral motion: the two ranges now predict different bearings.
  const Eigen::Vector3d a(0.0, 8.0, -4.0);
  for (int k = 0; k < 100; ++k) {
    ASSERT_TRUE(bank.Predict({uav, a, kDt}).ok());
    uav = PropagateUav(uav, a, kDt);
  }
  const double w0[2] = {bank.weight(0), bank.weight(1)};
  std::vector<Eigen::Vector3d> x_prior;
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(bank.live(i));
    x_prior.push_back(bank.component(i).Native().x);
  }
  const Bearing z{TrueBearing(object, uav).azimuth + 0.002,
                  TrueBearing(object, uav).elevation - 0.001};
  ASSERT_TRUE(bank.Update(uav, z).ok());
  ASSERT_TRUE(bank.live(0) && bank.live(1));
  double density[2];
  Eigen::Vector2d nu[2];
  Eigen::Matrix2d S[2];
  for (int i = 0; i < 2; ++i) {
    const Innovation& in = bank.component(i).LastInnovation();
    nu[i] = in.nu;
    S[i] = in.S;
    // Each innovation is the component's own, from its prior state.
    const Eigen::Vector2d h =
        BearingOf<double>(Eigen::Vector3d(x_prior[i] - uav.position));
    EXPECT_NEAR(nu[i](0), z.azimuth - h(0), 1e-12);
    EXPECT_NEAR(nu[i](1), z.elevation - h(1), 1e-12);
    density[i] = std::exp(-0.5 * nu[i].dot(S[i].inverse() * nu[i])) /
                 (2.0 * std::numbers::pi * std::sqrt(S[i].determinant()));
  }
  const double total = w0[0] * density[0] + w0[1] * density[1];
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(bank.weight(i), w0[i] * density[i] / total, 1e-12) << i;
  }
  // The step moved the weights: a test of the likelihood, not of equality.
  EXPECT_GT(std::abs(bank.weight(0) - w0[0]), 1e-3);
  // The innovation reported: moments over the weights before the update.
  const Eigen::Vector2d nu_bar = w0[0] * nu[0] + w0[1] * nu[1];
  Eigen::Matrix2d S_bar = Eigen::Matrix2d::Zero();
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector2d d = nu[i] - nu_bar;
    S_bar += w0[i] * (S[i] + d * d.transpose());
  }
  EXPECT_LT((bank.LastInnovation().nu - nu_bar).norm(), 1e-15);
  EXPECT_LT((bank.LastInnovation().S - S_bar).norm(), 1e-12 * S_bar.norm());
  EXPECT_TRUE(bank.LastInnovation().applied);
  // The estimate: the moments over the weights after it.
  Eigen::Vector3d x_bar = Eigen::Vector3d::Zero();
  for (int i = 0; i < 2; ++i) {
    x_bar += bank.weight(i) * bank.component(i).Native().x;
  }
  Eigen::Matrix3d P_bar = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 2; ++i) {
    const NativeEstimate e = bank.component(i).Native();
    P_bar += bank.weight(i) * (e.P + (e.x - x_bar) * (e.x - x_bar).transpose());
  }
  EXPECT_LT((bank.InertialPosition(uav) - x_bar).norm(), 1e-9);
  EXPECT_LT((bank.InertialCovariance(uav) - P_bar).norm(),
            1e-12 * P_bar.norm());
}

// ---------------------------------------------------------------- pruning

TEST(RangeParameterisedEkfTest, PruningDropsTheComponentsBelowTheThreshold) {
  // The first update with no pruning gives every weight; a threshold just
  // above the lightest one drops exactly that one, and the rest are
  // renormalised.
  const Eigen::Vector3d object(350.0, 40.0, -30.0);
  auto first_update = [&](double prune_weight) {
    auto bank = std::make_unique<RangeParameterisedEkf>(
        EstimatorBeliefs{}, Bank(8, 1.5, prune_weight), CartesianEkfOptions{});
    UavState uav = StraightStart();
    EXPECT_TRUE(bank->Initialize(uav, TrueBearing(object, uav), 400.0).ok());
    const Eigen::Vector3d a(0.0, 5.0, -2.0);
    EXPECT_TRUE(bank->Predict({uav, a, 0.5}).ok());
    uav = PropagateUav(uav, a, 0.5);
    EXPECT_TRUE(bank->Update(uav, TrueBearing(object, uav)).ok());
    return bank;
  };
  const auto all = first_update(0.0);
  ASSERT_EQ(all->live_components(), 8);
  int lightest = 0;
  for (int i = 1; i < 8; ++i) {
    if (all->weight(i) < all->weight(lightest)) lightest = i;
  }
  double second = 1.0;
  for (int i = 0; i < 8; ++i) {
    if (i != lightest) second = std::min(second, all->weight(i));
  }
  const double w = all->weight(lightest);
  ASSERT_LT(w, 0.5 * second);
  const auto pruned = first_update(std::sqrt(w * second));
  EXPECT_EQ(pruned->live_components(), 7);
  EXPECT_FALSE(pruned->live(lightest));
  EXPECT_EQ(pruned->weight(lightest), 0.0);
  for (int i = 0; i < 8; ++i) {
    if (i == lightest) continue;
    EXPECT_NEAR(pruned->weight(i), all->weight(i) / (1.0 - w), 1e-12) << i;
    // Pruning changes the weights only, not the components.
    EXPECT_EQ(pruned->component(i).Native().x, all->component(i).Native().x);
  }
  // A threshold above every weight keeps the heaviest alone.
  const auto one = first_update(0.49);
  EXPECT_EQ(one->live_components(), 1);
  EXPECT_NEAR(LiveWeightSum(*one), 1.0, 1e-15);
}

// ------------------------------------------------------- mixture helpers

TEST(GaussianMixtureTest, MergeOfTwoIdenticalComponentsIsThatComponent) {
  const WeightedGaussian<3> a{0.3, Eigen::Vector3d(100.0, -20.0, 5.0),
                              SomeCovariance()};
  const WeightedGaussian<3> m = Merge(a, a);
  EXPECT_NEAR(m.weight, 0.6, 1e-16);
  EXPECT_LT((m.mean - a.mean).norm(), 1e-13);
  EXPECT_LT((m.covariance - a.covariance).norm(), 1e-14);
  EXPECT_NEAR(SquaredDistance(a, a), 0.0, 1e-30);
}

TEST(GaussianMixtureTest, MergeKeepsTheMixturesMoments) {
  const Eigen::Matrix3d P = SomeCovariance();
  const WeightedGaussian<3> a{0.2, Eigen::Vector3d(100.0, -20.0, 5.0), P};
  const WeightedGaussian<3> b{0.5, Eigen::Vector3d(103.0, -19.0, 4.0), 2.0 * P};
  const WeightedGaussian<3> c{0.3, Eigen::Vector3d(140.0, -10.0, 1.0), 0.5 * P};
  const WeightedGaussian<3> abc[] = {a, b, c};
  const WeightedGaussian<3> merged[] = {Merge(a, b), c};
  const WeightedGaussian<3> before = MomentMatch<3>(abc);
  const WeightedGaussian<3> after = MomentMatch<3>(merged);
  EXPECT_NEAR(after.weight, before.weight, 1e-15);
  EXPECT_LT((after.mean - before.mean).norm(), 1e-12 * before.mean.norm());
  EXPECT_LT((after.covariance - before.covariance).norm(),
            1e-12 * before.covariance.norm());
  // The moments written out: mean and spread about it.
  const Eigen::Vector3d mean = 0.2 * a.mean + 0.5 * b.mean + 0.3 * c.mean;
  EXPECT_LT((before.mean - mean).norm(), 1e-12 * mean.norm());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const WeightedGaussian<3>& p : abc) {
    cov += p.weight *
           (p.covariance + (p.mean - mean) * (p.mean - mean).transpose());
  }
  EXPECT_LT((before.covariance - cov).norm(), 1e-12 * cov.norm());
  // The Mahalanobis distance in the sum of the covariances.
  const Eigen::Vector3d d = a.mean - b.mean;
  EXPECT_NEAR(SquaredDistance(a, b), d.dot((3.0 * P).inverse() * d),
              1e-10 * SquaredDistance(a, b));
}

TEST(GaussianMixtureTest, LogDensityIsTheGaussians) {
  Eigen::Matrix2d S;
  S << 4e-4, 1e-4, 1e-4, 9e-4;
  const Eigen::Vector2d x(0.01, -0.03);
  const double expected =
      std::log(std::exp(-0.5 * x.dot(S.inverse() * x)) /
               (2.0 * std::numbers::pi * std::sqrt(S.determinant())));
  EXPECT_NEAR(LogGaussianDensity<2>(x, S), expected, 1e-12);
  EXPECT_TRUE(std::isnan(LogGaussianDensity<2>(x, -S)));
}

// Exact bearings and a weave: the component whose interval holds the
// object takes the weight, the others merge or fall below prune_weight.
// delta = 0.9 makes R_k of eq 28 nearly the same at every component's
// range (see the next test).
RangeParameterisedEkf FlyNoiseFreeWeave(double delta, double prune_weight,
                                        double* error) {
  const Eigen::Vector3d object(240.0, 150.0, -60.0);  // 290 m
  EstimatorBeliefs beliefs;
  beliefs.delta = delta;
  RangeParameterisedEkf bank(beliefs, Bank(8, 1.5, prune_weight), {});
  UavState uav = StraightStart();
  EXPECT_TRUE(
      bank.Initialize(uav, TrueBearing(object, uav), 1.4 * object.norm()).ok());
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Vector3d a = Weave(k);
    EXPECT_TRUE(bank.Predict({uav, a, kDt}).ok());
    uav = PropagateUav(uav, a, kDt);
    EXPECT_TRUE(bank.Update(uav, TrueBearing(object, uav)).ok());
  }
  *error = (bank.InertialPosition(uav) - object).norm();
  return bank;
}

TEST(RangeParameterisedEkfTest, ParallaxLeavesTheComponentOfTheTrueRange) {
  double error = 0.0;
  // Measured: 0.066 m, with or without pruning (4 components left without);
  // the winner started at 406 * 1.5^-0.5 = 331 m, the interval [270, 406] m
  // that holds 290 m.
  const RangeParameterisedEkf bank = FlyNoiseFreeWeave(0.9, 1e-3, &error);
  std::printf("  error %.3g m with pruning", error);
  EXPECT_EQ(bank.live_components(), 1);
  EXPECT_TRUE(bank.live(3));
  EXPECT_LT(error, 0.25);
  // With no pruning only merges (and failures) drop components.
  const RangeParameterisedEkf unpruned = FlyNoiseFreeWeave(0.9, 0.0, &error);
  std::printf(", %.3g m without (%d live)\n", error,
              unpruned.live_components());
  EXPECT_LT(unpruned.live_components(), 8);
  EXPECT_LT(error, 0.25);
}

TEST(RangeParameterisedEkfTest, NoiseFreeBearingsFavourTheSmallestR) {
  // With the paper's delta = 0.99, sigma of eq 16 at 98 m is 0.66 of that
  // at 290 m: bearings with no noise at all are likeliest under the nearest
  // component's R_k, whose weight then wins the first 2 s. The weights
  // follow the noise model, not only the geometry.
  double error = 0.0;
  const RangeParameterisedEkf bank = FlyNoiseFreeWeave(0.99, 1e-3, &error);
  EXPECT_EQ(bank.live_components(), 1);
  EXPECT_TRUE(bank.live(0));
}

// ------------------------------------------------------------- failures

TEST(RangeParameterisedEkfTest, AComponentThatFailsIsDroppedNotTheBank) {
  // Head on along x towards an object at 120 m, guess 400 m: the nearest
  // component starts at 400 * 1.5^-3.5 = 97 m on the axis, and the UAV
  // flies through it (range below min_range in its predict).
  const Eigen::Vector3d object(120.0, 0.0, 0.0);
  EstimatorBeliefs beliefs;
  beliefs.min_range = 1.0;  // the 0.3 m steps pass within 0.14 m of it
  RangeParameterisedEkf bank(beliefs, Bank(8, 1.5, 0.0), {});
  UavState uav = StraightStart();
  ASSERT_TRUE(bank.Initialize(uav, TrueBearing(object, uav), 400.0).ok());
  const double nearest = bank.component(0).Native().x.x();
  ASSERT_NEAR(nearest, 400.0 * std::pow(1.5, -3.5), 1e-9);
  ASSERT_LT(nearest, object.x());
  double dropped_at = -1.0;  // the UAV's x when the component went
  for (int k = 0; uav.position.x() < 110.0; ++k) {
    const Status p = bank.Predict({uav, Eigen::Vector3d::Zero(), kDt});
    ASSERT_TRUE(p.ok()) << k << ": " << p.reason();
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), kDt);
    const Status u = bank.Update(uav, TrueBearing(object, uav));
    ASSERT_TRUE(u.ok()) << k << ": " << u.reason();
    if (dropped_at < 0.0 && !bank.live(0)) dropped_at = uav.position.x();
    ASSERT_NEAR(LiveWeightSum(bank), 1.0, 1e-12);
  }
  // Dropped when the UAV reached it: by its failed predict.
  EXPECT_NEAR(dropped_at, nearest, 1.0 + 0.3);
  EXPECT_GT(bank.live_components(), 0);
  // A Cartesian EKF at that range alone fails there.
  CartesianEkf alone(beliefs, {});
  UavState start = StraightStart();
  ASSERT_TRUE(alone.Initialize(start, {0.0, 0.0}, nearest).ok());
  const Status s =
      alone.Predict({start, Eigen::Vector3d::Zero(), nearest / 15.0});
  EXPECT_EQ(s.code(), FailureCode::kRangeBelowMinimum) << s.reason();
}

TEST(RangeParameterisedEkfTest, FailsWhenEveryComponentFailsAndKeepsItsState) {
  RangeParameterisedEkf bank({}, Bank(4, 1.5), {});
  EXPECT_EQ(
      bank.Predict({StraightStart(), Eigen::Vector3d::Zero(), kDt}).code(),
      FailureCode::kInvalidState);
  UavState uav = StraightStart();
  ASSERT_TRUE(bank.Initialize(uav, {0.1, 0.05}, 300.0).ok());
  const NativeEstimate before = bank.Native();
  const Status bad = bank.Update(uav, {std::nan(""), 0.0});
  EXPECT_EQ(bad.code(), FailureCode::kNonFinite);
  EXPECT_TRUE(Contains(bad.reason(), "rp_ekf")) << bad.reason();
  const Status motion = bank.Predict({uav, Eigen::Vector3d::Zero(), -kDt});
  ASSERT_FALSE(motion.ok());
  EXPECT_TRUE(Contains(motion.reason(), "every component failed"))
      << motion.reason();
  EXPECT_EQ(bank.live_components(), 4);
  EXPECT_EQ(bank.Native().x, before.x);
  EXPECT_EQ(bank.Native().P, before.P);
  EXPECT_EQ(bank.Initialize(uav, {0.1, 0.05}, 0.01).code(),
            FailureCode::kRangeBelowMinimum);
}

// ---------------------------------------------------- re-initialisation

TEST(RangeParameterisedEkfTest,
     ReinitializeSpreadsTheBankWithItsMeanOnThePoint) {
  const int n = 6;
  const double rho = 1.7;
  RangeParameterisedEkf bank({}, Bank(n, rho), {});
  UavState uav = StraightStart();
  ASSERT_TRUE(bank.Initialize(uav, {0.2, -0.1}, 350.0).ok());
  std::vector<double> initial_weights;
  for (int i = 0; i < n; ++i) initial_weights.push_back(bank.weight(i));
  for (int k = 0; k < 200; ++k) {
    ASSERT_TRUE(bank.Predict({uav, Weave(k + 400), kDt}).ok());
    uav = PropagateUav(uav, Weave(k + 400), kDt);
    ASSERT_TRUE(bank.Update(uav, {0.2 + 0.001 * k, -0.1}).ok());
  }
  const Eigen::Vector3d point(250.0, 80.0, -30.0);
  ASSERT_TRUE(bank.Reinitialize(uav, point).ok());
  EXPECT_LT((bank.InertialPosition(uav) - point).norm(), 1e-12 * 300.0);
  ASSERT_EQ(bank.live_components(), n);
  const Eigen::Vector3d u = (point - uav.position).normalized();
  const double c = RangeParameterisedEkf::IntervalCoefficientOfVariation(rho);
  for (int i = 0; i < n; ++i) {
    // The same weights as at Initialize (they do not depend on the guess),
    // the components on the point's line of sight, rho apart.
    EXPECT_NEAR(bank.weight(i), initial_weights[static_cast<std::size_t>(i)],
                1e-14);
    const NativeEstimate e = bank.component(i).Native();
    const Eigen::Vector3d rel = e.x - uav.position;
    EXPECT_LT((rel - rel.norm() * u).norm(), 1e-9 * rel.norm());
    EXPECT_NEAR(std::sqrt(u.dot(e.P * u)), c * rel.norm(), 1e-9 * rel.norm());
    if (i > 0) {
      const double previous =
          (bank.component(i - 1).Native().x - uav.position).norm();
      EXPECT_NEAR(rel.norm() / previous, rho, 1e-12);
    }
  }
  EXPECT_TRUE(IsSpd(bank.Native().P));
}

}  // namespace
}  // namespace avoidlab
