#include "avoidlab/metrics/cramer_rao.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "avoidlab/plant/bearing.h"

namespace avoidlab {
namespace {

constexpr double kWidthOfViewRad = 120.0 * std::numbers::pi / 180.0;

// The known-values flight: a static object at (400, 20, 10) m, the UAV from
// the origin at (15, 0, 0) m/s, one bearing every 0.1 s at t = 0, 0.1, ...,
// with the world's sigma of eq 16-17 at the true range (m0 = 20 %,
// delta = 0.99, w_v = 120 deg in radians).
const Eigen::Vector3d kObject(400.0, 20.0, 10.0);
const Eigen::Vector3d kVelocity(15.0, 0.0, 0.0);
constexpr double kStep = 0.1;  // s

Eigen::Vector3d RelativeAt(int step) {
  return kObject - kVelocity * (kStep * step);
}

// The information of the bearings at steps 0..last (inclusive).
BearingFisherInformation FlightInformation(int last) {
  BearingFisherInformation fisher;
  for (int k = 0; k <= last; ++k) {
    const Eigen::Vector3d d = RelativeAt(k);
    fisher.AddBearing(d,
                      BearingNoiseSigma(d.norm(), 20.0, 0.99, kWidthOfViewRad));
  }
  return fisher;
}

// Object at p = (100, 0, 0), sigma = 0.01 rad, so R^-1 = 1e4 I_2.
// From X1 = (0, 0, 0), d1 = (100, 0, 0):
//   d az/dp = (-d_y, d_x, 0)/(d_x^2 + d_y^2)           = (0, 0.01, 0)
//   d el/dp = (-d_x d_z, -d_y d_z, rho^2)/(|d|^2 rho)   = (0, 0, 0.01)
// From X2 = (0, 100, 0), d2 = (100, -100, 0), rho = |d| = 100 sqrt(2):
//   d az/dp = (100, 100, 0)/2e4                        = (0.005, 0.005, 0)
//   d el/dp = (0, 0, 2e4)/(2e4 * 100 sqrt(2))          = (0, 0, 1/(100 sqrt 2))
// J = 1e4 * sum of the outer products of the four rows:
//   J = [0.25 0.25 0; 0.25 1.25 0; 0 0 1.5]   [1/m^2]
// The x-y block has determinant 0.25, so
//   J^-1 = [5 -1 0; -1 1 0; 0 0 2/3]          [m^2],
// trace 20/3, and along the first line of sight (x) the range std is sqrt 5.
TEST(CramerRaoTest, TwoBearingsMatchHandComputedBound) {
  const Eigen::Vector3d object(100.0, 0.0, 0.0);
  constexpr double kSigma = 0.01;
  BearingFisherInformation fisher;
  fisher.AddBearing(object - Eigen::Vector3d(0.0, 0.0, 0.0), kSigma);
  fisher.AddBearing(object - Eigen::Vector3d(0.0, 100.0, 0.0), kSigma);
  EXPECT_EQ(fisher.bearings(), 2);

  Eigen::Matrix3d expected_information;
  expected_information << 0.25, 0.25, 0.0,  //
      0.25, 1.25, 0.0,                      //
      0.0, 0.0, 1.5;
  EXPECT_TRUE(fisher.information().isApprox(expected_information, 1e-12))
      << fisher.information();

  const std::optional<Eigen::Matrix3d> bound = fisher.Bound();
  ASSERT_TRUE(bound.has_value());
  Eigen::Matrix3d expected_bound;
  expected_bound << 5.0, -1.0, 0.0,  //
      -1.0, 1.0, 0.0,                //
      0.0, 0.0, 2.0 / 3.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR((*bound)(i, j), expected_bound(i, j), 1e-12)
          << "(" << i << ", " << j << ")";
    }
  }
  EXPECT_NEAR(fisher.RootTraceBound(), std::sqrt(20.0 / 3.0), 1e-12);
  EXPECT_NEAR(fisher.RangeSigmaBound(object), std::sqrt(5.0), 1e-12);

  fisher.Reset();
  EXPECT_EQ(fisher.bearings(), 0);
  EXPECT_TRUE(fisher.information().isZero(0.0));
  EXPECT_FALSE(fisher.Bound().has_value());
}

// The reference values of the known-R bound for the straight flight above.
TEST(CramerRaoTest, StraightFlightMatchesKnownValues) {
  struct Known {
    int last_step;  // bearings at steps 0..last_step, t = 0.1 step
    double root_trace;
    double tolerance;
  };
  const Known known[] = {{100, 430.4, 0.05},
                         {200, 33.31, 0.005},
                         {240, 5.33, 0.005},
                         {260, 0.973, 0.0005}};
  for (const Known& k : known) {
    const BearingFisherInformation fisher = FlightInformation(k.last_step);
    EXPECT_EQ(fisher.bearings(), k.last_step + 1);
    EXPECT_NEAR(fisher.RootTraceBound(), k.root_trace, k.tolerance)
        << "t = " << kStep * k.last_step << " s";
  }
}

// One bearing says nothing about the range: J has rank 2. A prior makes it
// invertible, and the bearing's information can only shrink the prior.
TEST(CramerRaoTest, SingleBearingNeedsPrior) {
  const Eigen::Vector3d relative = RelativeAt(0);
  const double sigma =
      BearingNoiseSigma(relative.norm(), 20.0, 0.99, kWidthOfViewRad);
  BearingFisherInformation fisher;
  fisher.AddBearing(relative, sigma);
  EXPECT_EQ(fisher.bearings(), 1);
  EXPECT_FALSE(fisher.Bound().has_value());
  EXPECT_TRUE(std::isnan(fisher.RootTraceBound()));
  EXPECT_TRUE(std::isnan(fisher.RangeSigmaBound(relative)));

  // A prior: 100 m along the line of sight, 5 m across it.
  const Eigen::Vector3d u = relative.normalized();
  const Eigen::Matrix3d prior =
      1e4 * u * u.transpose() +
      25.0 * (Eigen::Matrix3d::Identity() - u * u.transpose());
  ASSERT_TRUE(fisher.AddPrior(prior));
  const std::optional<Eigen::Matrix3d> bound = fisher.Bound();
  ASSERT_TRUE(bound.has_value());
  EXPECT_TRUE(bound->allFinite());
  EXPECT_TRUE(std::isfinite(fisher.RootTraceBound()));
  EXPECT_LT(fisher.RootTraceBound(), std::sqrt(prior.trace()));
  // prior - bound is positive semidefinite (information adds) ...
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> gain(prior - *bound);
  EXPECT_GE(gain.eigenvalues().minCoeff(), -1e-9 * prior.norm());
  // ... and the bearing adds nothing along the line of sight: the range
  // bound is the prior's.
  EXPECT_NEAR(fisher.RangeSigmaBound(relative), std::sqrt(u.dot(prior * u)),
              1e-9 * std::sqrt(u.dot(prior * u)));
}

// Two bearings 0.1 s apart at 400 m give J a reciprocal condition number of
// about 1e-8: still invertible, and the bound agrees with an inverse
// computed in long double.
TEST(CramerRaoTest, IllConditionedInformationIsStillInverted) {
  const BearingFisherInformation fisher = FlightInformation(1);
  const std::optional<Eigen::Matrix3d> bound = fisher.Bound();
  ASSERT_TRUE(bound.has_value());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(
      fisher.information());
  EXPECT_LT(eigen.eigenvalues()(0), 1e-6 * eigen.eigenvalues()(2));
  const Eigen::Matrix<long double, 3, 3> reference =
      fisher.information().cast<long double>().inverse();
  const Eigen::Matrix3d difference = *bound - reference.cast<double>();
  EXPECT_LT(difference.norm(), 1e-6 * bound->norm()) << difference;
}

// Early in the nearly collinear flight the bound along the line of sight is
// far above the cross-range bound: the range is almost unobservable.
TEST(CramerRaoTest, RangeBoundDominatesEarlyInFlight) {
  const BearingFisherInformation fisher = FlightInformation(100);  // 10 s
  const std::optional<Eigen::Matrix3d> bound = fisher.Bound();
  ASSERT_TRUE(bound.has_value());
  const Eigen::Vector3d relative = RelativeAt(100);
  const double range_sigma = fisher.RangeSigmaBound(relative);
  const Eigen::Vector3d u = relative.normalized();
  const Eigen::Matrix3d cross =
      Eigen::Matrix3d::Identity() - u * u.transpose();  // projector
  const double cross_range_sigma = std::sqrt((cross * *bound * cross).trace());
  EXPECT_GT(range_sigma, 20.0 * cross_range_sigma)
      << range_sigma << " m vs " << cross_range_sigma << " m";
  // Nearly all of the trace is along the line of sight.
  EXPECT_NEAR(range_sigma, fisher.RootTraceBound(),
              0.01 * fisher.RootTraceBound());
}

TEST(CramerRaoTest, AddPriorRejectsNonSpdMatrix) {
  BearingFisherInformation fisher;
  fisher.AddBearing(RelativeAt(0), 0.01);
  const Eigen::Matrix3d before = fisher.information();

  const Eigen::Matrix3d indefinite =
      Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  const Eigen::Matrix3d singular = Eigen::Vector3d(1.0, 1.0, 0.0).asDiagonal();
  Eigen::Matrix3d unsymmetric = Eigen::Matrix3d::Identity();
  unsymmetric(0, 1) = 0.5;
  Eigen::Matrix3d not_finite = Eigen::Matrix3d::Identity();
  not_finite(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(fisher.AddPrior(indefinite));
  EXPECT_FALSE(fisher.AddPrior(singular));
  EXPECT_FALSE(fisher.AddPrior(unsymmetric));
  EXPECT_FALSE(fisher.AddPrior(not_finite));
  EXPECT_FALSE(fisher.AddPrior(Eigen::Matrix3d::Zero()));
  EXPECT_TRUE(fisher.information() == before);

  // An SPD prior adds exactly its inverse.
  Eigen::Matrix3d spd;
  spd << 4.0, 1.0, 0.0,  //
      1.0, 3.0, 0.5,     //
      0.0, 0.5, 2.0;
  EXPECT_TRUE(fisher.AddPrior(spd));
  EXPECT_TRUE((fisher.information() - before).isApprox(spd.inverse(), 1e-12));
}

// The world draws the range guess uniformly within +-50 % of the truth,
// so at a true range of 100 m its error has std 50 / sqrt(3) = 28.868 m.
// Object at (100, 0, 0), first bearing from the origin with sigma = 0.01
// rad: the bearing gives 1e4 * (0.01)^2 = 1 [1/m^2] on y and on z (see
// TwoBearingsMatchHandComputedBound) and nothing on x; the range guess
// gives 1 / 28.868^2 = 3 / 2500 = 0.0012 on x. So J = diag(0.0012, 1, 1),
// J^-1 = diag(833.33, 1, 1): the range bound is the guess's own std.
TEST(CramerRaoTest, RangeGuessPriorMatchesHandComputedCase) {
  EXPECT_NEAR(RangeGuessSigma(100.0, 0.5), 50.0 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(RangeGuessSigma(300.0, 0.5), 0.2887 * 300.0, 0.01);

  const Eigen::Vector3d relative(100.0, 0.0, 0.0);
  BearingFisherInformation fisher;
  fisher.AddRangePrior(relative, RangeGuessSigma(100.0, 0.5));
  fisher.AddBearing(relative, 0.01);
  const Eigen::Matrix3d expected_information =
      Eigen::Vector3d(0.0012, 1.0, 1.0).asDiagonal();
  EXPECT_TRUE(fisher.information().isApprox(expected_information, 1e-12))
      << fisher.information();
  EXPECT_EQ(fisher.bearings(), 1);  // the range guess is not a bearing
  const std::optional<Eigen::Matrix3d> bound = fisher.Bound();
  ASSERT_TRUE(bound.has_value());
  EXPECT_NEAR((*bound)(0, 0), 2500.0 / 3.0, 1e-9);
  EXPECT_NEAR((*bound)(1, 1), 1.0, 1e-12);
  EXPECT_NEAR((*bound)(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(fisher.RangeSigmaBound(relative), 50.0 / std::sqrt(3.0), 1e-9);
  EXPECT_NEAR(fisher.RootTraceBound(), std::sqrt(2500.0 / 3.0 + 2.0), 1e-9);

  // Along an oblique line of sight the information is u u^T / sigma^2.
  const Eigen::Vector3d oblique(30.0, 40.0, 0.0);  // |.| = 50, u = (.6, .8, 0)
  BearingFisherInformation range_only;
  range_only.AddRangePrior(oblique, 2.0);
  Eigen::Matrix3d expected = Eigen::Matrix3d::Zero();
  expected.topLeftCorner<2, 2>() << 0.36, 0.48, 0.48, 0.64;
  EXPECT_TRUE(range_only.information().isApprox(expected / 4.0, 1e-12));
  // Nothing for a zero or non-finite sigma or a zero vector.
  range_only.AddRangePrior(oblique, 0.0);
  range_only.AddRangePrior(oblique, std::numeric_limits<double>::infinity());
  range_only.AddRangePrior(Eigen::Vector3d::Zero(), 1.0);
  EXPECT_TRUE(range_only.information().isApprox(expected / 4.0, 1e-12));
}

// Range-dependent noise: the size of sigma(r) (eq 16-17) carries
// information about the range, 4 (d log sigma / d r)^2 along the line of
// sight per bearing. The slope against a central difference of
// log BearingNoiseSigma, and the term against a hand-computed case: at
// (100, 0, 0) with sigma 0.01 and slope 0.002 /m the x-x information is
// 4 * 0.002^2 = 1.6e-5 [1/m^2] beside the angles' 1 on y and z.
TEST(CramerRaoTest, RangeDependentNoiseAddsRangeInformation) {
  for (const double r : {30.0, 150.0, 400.0}) {
    const double h = 1e-4 * r;
    const double numeric =
        (std::log(BearingNoiseSigma(r + h, 20.0, 0.99, kWidthOfViewRad)) -
         std::log(BearingNoiseSigma(r - h, 20.0, 0.99, kWidthOfViewRad))) /
        (2.0 * h);
    EXPECT_NEAR(BearingNoiseLogSlope(r, 0.99), numeric, 1e-7 * numeric) << r;
  }
  BearingFisherInformation fisher;
  fisher.AddBearing(Eigen::Vector3d(100.0, 0.0, 0.0), 0.01, 0.002);
  const Eigen::Matrix3d expected =
      Eigen::Vector3d(1.6e-5, 1.0, 1.0).asDiagonal();
  EXPECT_TRUE(fisher.information().isApprox(expected, 1e-12))
      << fisher.information();
  EXPECT_EQ(fisher.bearings(), 1);
}

}  // namespace
}  // namespace avoidlab
