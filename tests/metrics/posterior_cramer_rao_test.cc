#include "avoidlab/metrics/posterior_cramer_rao.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "avoidlab/metrics/cramer_rao.h"
#include "avoidlab/plant/bearing.h"

namespace avoidlab {
namespace {

using Matrix6 = PosteriorFisherInformation::Matrix6;
constexpr double kViewWidthRad = 120.0 * std::numbers::pi / 180.0;

double MatrixRelativeDifference(const Eigen::MatrixXd& a,
                                const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

// A still object: the posterior bound is today's bound of the static
// object, prediction or not, on the same range guess and bearings.
TEST(PosteriorCramerRao, AStillObjectHasTheStaticBound) {
  const Eigen::Vector3d object(400.0, 20.0, 10.0), velocity(15.0, 0.0, 0.0);
  BearingFisherInformation still;
  PosteriorFisherInformation posterior(ObjectMotionModel{});
  still.AddRangePrior(object, 0.29 * object.norm());
  posterior.AddRangePrior(object, 0.29 * object.norm());
  for (int k = 0; k <= 200; ++k) {
    const Eigen::Vector3d d = object - velocity * (0.1 * k);
    const double sigma = BearingNoiseSigma(d.norm(), 20.0, 0.99, kViewWidthRad);
    const double slope = BearingNoiseLogSlope(d.norm(), 0.99);
    still.AddBearing(d, sigma, slope);
    posterior.AddBearing(d, sigma, slope);
    posterior.Predict(0.1);
    if (k % 50 != 0) continue;
    const auto a = still.Bound();
    const auto b = posterior.Bound();
    ASSERT_TRUE(a && b) << k;
    const Eigen::Matrix3d position = b->topLeftCorner<3, 3>();
    const Eigen::Matrix3d velocity = b->bottomRightCorner<3, 3>();
    EXPECT_EQ(*a, position) << k;
    EXPECT_EQ(velocity, Eigen::Matrix3d::Zero());
    EXPECT_EQ(posterior.PositionRootTraceBound(), still.RootTraceBound());
  }
}

// One axis of a linear-Gaussian problem, written out by hand: the state
// (y, v_y) under nearly constant velocity, measured as y with variance s2
// every step. The bound is the Kalman filter's covariance (the Riccati
// recursion), here in scalars.
struct AxisCovariance {
  double p11, p12, p22;
  void Predict(double dt, double q) {
    const double n11 =
        p11 + 2.0 * dt * p12 + dt * dt * p22 + q * dt * dt * dt / 3.0;
    const double n12 = p12 + dt * p22 + q * dt * dt / 2.0;
    const double n22 = p22 + q * dt;
    p11 = n11, p12 = n12, p22 = n22;
  }
  void Update(double s2) {
    const double s = p11 + s2;
    const double n11 = p11 - p11 * p11 / s;
    const double n12 = p12 - p11 * p12 / s;
    const double n22 = p22 - p12 * p12 / s;
    p11 = n11, p12 = n12, p22 = n22;
  }
};

// The object along +x at range r from the UAV, both moving alike: every
// bearing measures y / r (azimuth) and z / r (elevation) with std sigma,
// nothing along x. So y and z are each the hand-written Kalman filter with
// s2 = (r sigma)^2, and x is prediction alone.
TEST(PosteriorCramerRao, ALinearGaussianCaseByHand) {
  const double q = 0.05, dt = 0.5, r = 300.0, sigma = 0.01;
  const double sp = 30.0, sv = 4.0;  // prior stds
  PosteriorFisherInformation pcrb(
      ObjectMotionModel{ObjectMotion::kNearlyConstantVelocity, q});
  Matrix6 P0 = Matrix6::Zero();
  P0.diagonal() << sp * sp, sp * sp, sp * sp, sv * sv, sv * sv, sv * sv;
  ASSERT_TRUE(pcrb.AddPrior(P0));
  AxisCovariance measured{sp * sp, 0.0, sv * sv};
  AxisCovariance unmeasured = measured;
  const Eigen::Vector3d relative(r, 0.0, 0.0);
  const double s2 = r * sigma * r * sigma;
  pcrb.AddBearing(relative, sigma);
  measured.Update(s2);
  for (int k = 1; k <= 40; ++k) {
    pcrb.Predict(dt);
    measured.Predict(dt, q);
    unmeasured.Predict(dt, q);
    pcrb.AddBearing(relative, sigma);
    measured.Update(s2);
    const auto P = pcrb.Bound();
    ASSERT_TRUE(P) << k;
    // Order [x y z vx vy vz]: y is 1 and 4, z is 2 and 5, x is 0 and 3.
    for (int axis : {1, 2}) {
      EXPECT_NEAR((*P)(axis, axis), measured.p11, 1e-9 * measured.p11) << k;
      EXPECT_NEAR((*P)(axis, axis + 3), measured.p12,
                  1e-9 * std::abs(measured.p12) + 1e-12)
          << k;
      EXPECT_NEAR((*P)(axis + 3, axis + 3), measured.p22, 1e-9 * measured.p22)
          << k;
    }
    EXPECT_NEAR((*P)(0, 0), unmeasured.p11, 1e-9 * unmeasured.p11) << k;
    EXPECT_NEAR((*P)(3, 3), unmeasured.p22, 1e-9 * unmeasured.p22) << k;
    EXPECT_NEAR((*P)(0, 1), 0.0, 1e-9 * measured.p11) << k;
  }
  EXPECT_NEAR(pcrb.HorizontalRootTraceBound(),
              std::sqrt(unmeasured.p11 + measured.p11), 1e-9);
}

// Constant velocity without noise: the prediction moves the information
// exactly (J' = F^-T J F^-1); predicting forward and back returns it.
TEST(PosteriorCramerRao, ConstantVelocityPredictionIsExact) {
  PosteriorFisherInformation pcrb(
      ObjectMotionModel{ObjectMotion::kConstantVelocity, 0.0});
  Matrix6 P0 = Matrix6::Identity();
  P0(0, 3) = P0(3, 0) = 0.3;
  ASSERT_TRUE(pcrb.AddPrior(P0));
  const Matrix6 J0 = pcrb.information();
  pcrb.Predict(2.0);
  const ObjectMotionModel cv{ObjectMotion::kConstantVelocity, 0.0};
  const Matrix6 F = cv.Transition(2.0);
  const auto P = pcrb.Bound();
  ASSERT_TRUE(P);
  EXPECT_LT(MatrixRelativeDifference(*P, F * P0 * F.transpose()), 1e-12);
  pcrb.Predict(-2.0);
  EXPECT_LT(MatrixRelativeDifference(pcrb.information(), J0), 1e-12);
}

// Without a prior the information of one bearing is singular; the
// information form predicts it anyway, and a moving object's bound stays
// undefined until the state is observable.
TEST(PosteriorCramerRao, SingularInformationPredictsInTheInformationForm) {
  PosteriorFisherInformation pcrb(
      ObjectMotionModel{ObjectMotion::kNearlyConstantVelocity, 0.1});
  pcrb.AddBearing(Eigen::Vector3d(100.0, 5.0, 2.0), 0.01);
  EXPECT_FALSE(pcrb.Bound());
  EXPECT_TRUE(std::isnan(pcrb.PositionRootTraceBound()));
  pcrb.Predict(1.0);
  EXPECT_TRUE(pcrb.information().allFinite());
  EXPECT_FALSE(pcrb.Bound());
  Matrix6 bad = Matrix6::Identity();
  bad(0, 0) = -1.0;
  EXPECT_FALSE(pcrb.AddPrior(bad));
}

}  // namespace
}  // namespace avoidlab
