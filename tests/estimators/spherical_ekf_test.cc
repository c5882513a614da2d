// The spherical EKF (eq 18-30): options, the update against a hand-written
// Kalman filter, covariance health under noise, noise-free convergence,
// re-initialisation and the inertial covariance.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include "avoidlab/estimators/relative_ekf.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"
#include "avoidlab/testing/central_differences.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using namespace testing_support;

TEST(EstimatorOptionsTest, DefaultsAreValid) {
  EXPECT_TRUE(EstimatorOptions().Validate().ok());
}

TEST(EstimatorOptionsTest, OutOfRangeValuesNameTheKeyAndRange) {
  struct Case {
    void (*set)(EstimatorOptions&);
    const char* key;
    const char* range;
  };
  const Case cases[] = {
      {[](EstimatorOptions& o) { o.q_range = -0.1; }, "estimator.q_range",
       "[0, inf)"},
      {[](EstimatorOptions& o) { o.a1 = 0.0; }, "estimator.a1", "(0, inf)"},
      {[](EstimatorOptions& o) { o.e_r_fraction = -1.0; },
       "estimator.e_r_fraction", "(0, inf)"},
      {[](EstimatorOptions& o) { o.m0 = 0.0; }, "estimator.m0", "(0, 100]"},
      {[](EstimatorOptions& o) { o.delta = 1.0; }, "estimator.delta", "(0, 1)"},
      {[](EstimatorOptions& o) { o.width_of_view_deg = 181.0; },
       "estimator.width_of_view_deg", "(0, 180]"},
      {[](EstimatorOptions& o) { o.rk4_substeps = 0; },
       "estimator.rk4_substeps", "[1, 1000]"},
      {[](EstimatorOptions& o) { o.min_range = 0.0; }, "estimator.min_range",
       "(0, inf)"},
      {[](EstimatorOptions& o) { o.a2 = std::nan(""); }, "estimator.a2", "NaN"},
  };
  for (const Case& c : cases) {
    EstimatorOptions options;
    c.set(options);
    const Status s = options.Validate();
    ASSERT_FALSE(s.ok()) << c.key;
    EXPECT_TRUE(Contains(s.reason(), c.key));
    EXPECT_TRUE(Contains(s.reason(), c.range));
  }
}

TEST(EstimatorOptionsTest, DescribesEveryFieldAndTheTunables) {
  EstimatorOptions options;
  FieldCollector c;
  options.DescribeFields(c);
  EXPECT_EQ(c.all,
            (std::set<std::string>{
                "obstacles", "destination", "q_range", "q_azimuth",
                "q_elevation", "q_interpretation", "a1", "a2", "a3",
                "e_r_fraction", "e_r", "m0", "delta", "width_of_view_deg",
                "propagator", "rk4_substeps", "rk4_covariance", "min_range"}));
  EXPECT_EQ(c.tunable,
            (std::set<std::string>{"q_range", "q_azimuth", "q_elevation", "a1",
                                   "a2", "a3", "e_r_fraction", "m0", "delta"}));
}

TEST(SphericalEkfTest, InitializeUsesFirstBearingRangeGuessAndEq19) {
  EstimatorOptions options;
  options.a1 = 1.5;
  options.a2 = 2.5;
  options.a3 = 3.5;
  options.e_r_fraction = 0.4;
  options.m0 = 10.0;
  options.width_of_view_deg = 90.0;
  SphericalEkf ekf(options);
  ASSERT_TRUE(ekf.Initialize(StraightStart(), {0.1, -0.2}, 300.0).ok());
  const NativeEstimate n = ekf.Native();
  EXPECT_TRUE(n.x.isApprox(Eigen::Vector3d(300.0, 0.1, -0.2), 1e-15));
  const double e_r = 0.4 * 300.0;
  const double angle = 10.0 * (std::numbers::pi / 2.0) / 100.0;
  const Eigen::Vector3d expected(1.5 * e_r * e_r, 2.5 * angle * angle,
                                 3.5 * angle * angle);
  EXPECT_TRUE(n.P.diagonal().isApprox(expected, 1e-14));
  EXPECT_TRUE(n.P.isDiagonal());
  EXPECT_EQ(n.P, ekf.InitialCovariance());
}

TEST(SphericalEkfTest, MeasurementCovarianceUsesTheFiltersOwnModel) {
  EstimatorOptions options;
  options.m0 = 15.0;
  options.delta = 0.98;
  options.width_of_view_deg = 60.0;
  SphericalEkf ekf(options);
  const double sigma =
      BearingNoiseSigma(123.0, 15.0, 0.98, std::numbers::pi / 3.0);
  const Eigen::Matrix2d R = ekf.MeasurementCovariance(123.0);
  EXPECT_NEAR(R(0, 0), sigma * sigma, 1e-15);
  EXPECT_NEAR(R(1, 1), sigma * sigma, 1e-15);
  EXPECT_EQ(R(0, 1), 0.0);
  EXPECT_EQ(R(1, 0), 0.0);
}

TEST(SphericalEkfTest, CallsBeforeInitializeFail) {
  SphericalEkf ekf({});
  UavMotion motion;
  motion.start = StraightStart();
  motion.dt = kDt;
  EXPECT_FALSE(ekf.Predict(motion).ok());
  EXPECT_FALSE(ekf.Update(StraightStart(), {0.0, 0.0}).ok());
  EXPECT_FALSE(
      ekf.Reinitialize(StraightStart(), Eigen::Vector3d(100, 0, 0)).ok());
}

TEST(SphericalEkfTest, SingleUpdateMatchesHandWrittenKalmanUpdate) {
  // Build a full (correlated) P with a few manoeuvring steps, then compare
  // one more update against K = P C^T (C P C^T + R)^-1, x + K nu,
  // P = (I - K C) P, written independently.
  const Eigen::Vector3d object(300.0, 40.0, -25.0);
  SphericalEkf ekf({});
  UavState uav = StraightStart();
  ASSERT_TRUE(ekf.Initialize(uav, TrueBearing(object, uav), 420.0).ok());
  const Eigen::Vector3d acceleration(0.0, 6.0, -4.0);
  for (int k = 0; k < 5; ++k) {
    ASSERT_TRUE(ekf.Predict({uav, acceleration, kDt}).ok());
    uav = PropagateUav(uav, acceleration, kDt);
    ASSERT_TRUE(ekf.Update(uav, TrueBearing(object, uav)).ok());
  }
  ASSERT_TRUE(ekf.Predict({uav, acceleration, kDt}).ok());
  uav = PropagateUav(uav, acceleration, kDt);

  const NativeEstimate prior = ekf.Native();
  const Bearing z{TrueBearing(object, uav).azimuth + 0.01,
                  TrueBearing(object, uav).elevation - 0.02};
  Eigen::Matrix<double, 2, 3> C;
  C << 0, 1, 0, 0, 0, 1;
  const Eigen::Matrix2d R = ekf.MeasurementCovariance(prior.x(0));
  const Eigen::Matrix<double, 3, 2> K =
      prior.P * C.transpose() * (C * prior.P * C.transpose() + R).inverse();
  const Eigen::Vector2d nu(z.azimuth - prior.x(1), z.elevation - prior.x(2));
  const Eigen::Vector3d x_expected = prior.x + K * nu;
  const Eigen::Matrix3d P_expected =
      (Eigen::Matrix3d::Identity() - K * C) * prior.P;

  ASSERT_TRUE(ekf.Update(uav, z).ok());
  const NativeEstimate post = ekf.Native();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(post.x(i), x_expected(i),
                1e-10 * std::max(1.0, std::abs(x_expected(i))));
  }
  EXPECT_LT((post.P - P_expected).norm(), 1e-10 * P_expected.norm())
      << post.P << "\nvs\n"
      << P_expected;
  // The range variance must have dropped through the cross-covariance.
  EXPECT_LT(post.P(0, 0), prior.P(0, 0));
}

TEST(SphericalEkfTest, AzimuthInnovationIsWrapped) {
  // Object just behind the UAV across the +-pi cut: the measurement at
  // -pi + 0.01 and the estimate at pi - 0.01 are 0.02 rad apart, not 2 pi.
  SphericalEkf ekf({});
  UavState uav;
  ASSERT_TRUE(ekf.Initialize(uav, {std::numbers::pi - 0.01, 0.0}, 100.0).ok());
  ASSERT_TRUE(ekf.Update(uav, {-std::numbers::pi + 0.01, 0.0}).ok());
  const double theta = ekf.Native().x(1);
  EXPECT_GT(std::abs(theta), std::numbers::pi - 0.01) << theta;
  EXPECT_LE(theta, std::numbers::pi);
  EXPECT_GT(theta, -std::numbers::pi);
}

TEST(SphericalEkfTest, NoiseFreePrerunConvergesInAngle) {
  // Paper pre-run: 10 s straight at 15 m/s, dt 0.02, object ~400 m ahead
  // with a lateral offset, range guess 40 % too long, noise-free bearings.
  //
  // Tolerance: the bearings are exact, so the only angle error is what each
  // prediction with the wrong range adds, divided by the steady-state gain.
  // The model's angle rate is ~|V| sin(angle) / r (3e-3 .. 9e-3 rad/s here),
  // and the range error (+40 % at the start) is barely observable from this
  // near-collinear flight, so each step drifts ~1e-5 .. 4e-5 rad; the gain
  // P_theta / (P_theta + R) is ~0.13 (P_theta ~ 2.9e-3 from Q = 0.025
  // rad^2/s, R ~ 1.9e-2 rad^2 at the estimated range). That is ~1e-4 ..
  // 3e-4 rad (measured: 3.6e-4 rad azimuth, 2e-4 rad elevation at 10 s).
  // 1e-3 rad keeps a margin of ~3, while a filter that under-weights the
  // measurements or mis-signs the innovation drifts by more than 1e-2 rad.
  const Eigen::Vector3d object(400.0, 35.0, -20.0);
  UavState uav = StraightStart();
  const double true_range = object.norm();
  SphericalEkf ekf({});
  ASSERT_TRUE(
      ekf.Initialize(uav, TrueBearing(object, uav), 1.4 * true_range).ok());
  ASSERT_TRUE(IsSpd(ekf.Native().P));
  const int steps = static_cast<int>(std::lround(10.0 / kDt));
  for (int k = 0; k < steps; ++k) {
    ASSERT_TRUE(ekf.Predict({uav, Eigen::Vector3d::Zero(), kDt}).ok());
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), kDt);
    ASSERT_TRUE(IsSpd(ekf.Native().P)) << "after predict " << k;
    ASSERT_TRUE(ekf.Update(uav, TrueBearing(object, uav)).ok());
    ASSERT_TRUE(IsSpd(ekf.Native().P)) << "after update " << k;
  }
  const Eigen::Vector3d truth =
      CartesianToSpherical<double>(Eigen::Vector3d(object - uav.position));
  const Eigen::Vector3d x = ekf.Native().x;
  EXPECT_LT(std::abs(WrapAngle(x(1) - truth(1))), 1e-3);
  EXPECT_LT(std::abs(x(2) - truth(2)), 1e-3);
}

TEST(SphericalEkfTest, CovarianceStaysSpdUnderNoisyBearings) {
  ASSERT_NO_FATAL_FAILURE(ExpectSpdUnderNoisyBearings(
      [&] { return std::make_unique<SphericalEkf>(EstimatorOptions{}); }));
}

TEST(SphericalEkfTest, DiscreteQAddsTheStepCovarianceOnce) {
  // With Q added once per interval, a zero-motion step must give P0 + Q.
  EstimatorOptions options;
  options.q_interpretation = NoiseInterpretation::kDiscrete;
  SphericalEkf ekf(options);
  UavState still;
  ASSERT_TRUE(ekf.Initialize(still, {0.2, 0.1}, 200.0).ok());
  const Eigen::Matrix3d P0 = ekf.Native().P;
  ASSERT_TRUE(ekf.Predict({still, Eigen::Vector3d::Zero(), kDt}).ok());
  const Eigen::Matrix3d expected =
      P0 + Eigen::Matrix3d(Eigen::Vector3d(0.2, 0.025, 0.025).asDiagonal());
  EXPECT_TRUE(ekf.Native().P.isApprox(expected, 1e-14));
}

TEST(SphericalEkfTest, DiscreteQTimesDtApproximatesContinuousQ) {
  // docs/NOTES.md §1.5: a discrete Q of q dt is the first-order equivalent of a
  // continuous q. Over one 0.02 s step the two must agree to O(dt^2).
  const Eigen::Vector3d object(200.0, 30.0, 10.0);
  EstimatorOptions continuous;
  // RK4 takes the same steps whatever P is, so x must agree bit for bit
  // (CVODE's adaptive steps depend on P).
  continuous.propagator = PropagatorKind::kRk4;
  EstimatorOptions discrete = continuous;
  discrete.q_interpretation = NoiseInterpretation::kDiscrete;
  discrete.q_range = continuous.q_range * kDt;
  discrete.q_azimuth = continuous.q_azimuth * kDt;
  discrete.q_elevation = continuous.q_elevation * kDt;
  SphericalEkf a(continuous), b(discrete);
  UavState uav = StraightStart();
  ASSERT_TRUE(a.Initialize(uav, TrueBearing(object, uav), 250.0).ok());
  ASSERT_TRUE(b.Initialize(uav, TrueBearing(object, uav), 250.0).ok());
  const Eigen::Matrix3d P0 = a.Native().P;
  ASSERT_TRUE(a.Predict({uav, Eigen::Vector3d(0, 3, 1), kDt}).ok());
  ASSERT_TRUE(b.Predict({uav, Eigen::Vector3d(0, 3, 1), kDt}).ok());
  const Eigen::Matrix3d dPa = a.Native().P - P0;
  const Eigen::Matrix3d dPb = b.Native().P - P0;
  EXPECT_LT((dPa - dPb).norm(), 1e-2 * dPa.norm());
  EXPECT_EQ(a.Native().x, b.Native().x);
}

TEST(SphericalEkfTest, RangeBelowMinRangeIsReportedWithItsValue) {
  // Head on at 15 m/s from 1 m: after 0.04 s the range is 0.4 m < 0.5 m.
  EstimatorOptions options;
  options.min_range = 0.5;
  SphericalEkf ekf(options);
  UavState uav = StraightStart();
  ASSERT_TRUE(ekf.Initialize(uav, {0.0, 0.0}, 1.0).ok());
  const Status s = ekf.Predict({uav, Eigen::Vector3d::Zero(), 0.04});
  ASSERT_FALSE(s.ok());
  // Names the offending value (0.4 up to rounding) and the limit.
  EXPECT_TRUE(Contains(s.reason(), "range estimate 0.")) << s.reason();
  EXPECT_TRUE(Contains(s.reason(), "min_range 0.5")) << s.reason();
  // The failed step leaves the last good state in place.
  EXPECT_EQ(ekf.Native().x(0), 1.0);
}

TEST(SphericalEkfTest, ReinitializeReproducesTheInertialPoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-300.0, 300.0);
  SphericalEkf ekf({});
  UavState uav = StraightStart();
  ASSERT_TRUE(ekf.Initialize(uav, {0.05, 0.02}, 350.0).ok());
  const Eigen::Matrix3d P0 = ekf.InitialCovariance();
  for (int trial = 0; trial < 100; ++trial) {
    uav.position = Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    uav.velocity = Eigen::Vector3d(12.0, coord(rng) / 60.0, coord(rng) / 60.0);
    const Eigen::Vector3d point(coord(rng), coord(rng), coord(rng));
    ASSERT_TRUE(ekf.Reinitialize(uav, point).ok());
    EXPECT_LT((ekf.InertialPosition(uav) - point).norm(), 1e-9);
    // Step 6: P0 again, with the e_R of Initialize (350 m guess).
    EXPECT_EQ(ekf.Native().P, P0);
  }
}

TEST(SphericalEkfTest, InertialCovarianceIsJacobianTransportOfP) {
  // J P J^T with J = d(eq 7)/d(r, theta, phi) by central differences.
  const Eigen::Vector3d object(250.0, -60.0, 30.0);
  SphericalEkf ekf({});
  UavState uav = StraightStart();
  ASSERT_TRUE(ekf.Initialize(uav, TrueBearing(object, uav), 200.0).ok());
  const Eigen::Vector3d a(0.0, -5.0, 4.0);
  for (int k = 0; k < 20; ++k) {
    ASSERT_TRUE(ekf.Predict({uav, a, kDt}).ok());
    uav = PropagateUav(uav, a, kDt);
    ASSERT_TRUE(ekf.Update(uav, TrueBearing(object, uav)).ok());
  }
  const NativeEstimate n = ekf.Native();
  const Eigen::Matrix3d J = CentralDifferenceJacobian(
      [](const Eigen::Vector3d& s) { return SphericalToCartesian<double>(s); },
      n.x, Eigen::Vector3d(1e-6 * n.x(0), 1e-6, 1e-6));
  const Eigen::Matrix3d expected = J * n.P * J.transpose();
  const Eigen::Matrix3d actual = ekf.InertialCovariance(uav);
  EXPECT_LT((actual - expected).norm(), 1e-7 * expected.norm());
  EXPECT_TRUE(IsSpd(actual));
  EXPECT_LT((ekf.InertialPosition(uav) -
             (uav.position + SphericalToCartesian<double>(n.x)))
                .norm(),
            1e-12);
}

}  // namespace
}  // namespace avoidlab
