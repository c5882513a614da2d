// The iterated spherical EKF: one step is the paper's filter bit for bit,
// more steps reach the fixed point x+ = x- + K(R_k(r+)) nu of the
// Gauss-Newton iteration (C is linear, so only R_k of eq 28 changes between
// iterates), and the step limit holds.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>

#include "avoidlab/estimators/relative_ekf.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using testing_support::IsSpd;

// A noisy straight flight towards an object 300 m ahead, 20 m off axis.
struct NoisyFlight {
  Eigen::Vector3d object{300.0, 20.0, -10.0};
  std::mt19937 rng{11};
  std::normal_distribution<double> normal;
  Bearing Measure(const UavState& uav) {
    const Eigen::Vector3d rel = object - uav.position;
    const double sigma = BearingNoiseSigma(rel.norm(), 20.0, 0.99,
                                           testing_support::kWidthOfViewRad);
    const Eigen::Vector2d b = BearingOf<double>(rel);
    return {b(0) + sigma * normal(rng), b(1) + sigma * normal(rng)};
  }
};

// Initialises 300 m out and predicts 0.5 s of lateral acceleration, which
// builds a range-angle correlation, so a bearing innovation moves r; `uav`
// ends where the prediction did.
::testing::AssertionResult StartWithCorrelation(IteratedEkf& ekf,
                                                UavState& uav) {
  uav = UavState{};
  uav.velocity = {15.0, 0.0, 0.0};
  if (!ekf.Initialize(uav, {0.1, -0.05}, 300.0).ok()) {
    return ::testing::AssertionFailure() << "initialize failed";
  }
  const UavMotion m{uav, Eigen::Vector3d(0.0, 4.0, -1.0), 0.5};
  if (Status s = ekf.Predict(m); !s.ok()) {
    return ::testing::AssertionFailure() << s.reason();
  }
  uav = PropagateUav(uav, m.acceleration, 0.5);
  return ::testing::AssertionSuccess();
}

TEST(IteratedEkfTest, OneStepIsTheSphericalEkfBitForBit) {
  EstimatorOptions options;
  options.propagator = PropagatorKind::kRk4;
  options.Section<IteratedEkfOptions>().max_iterations = 1;
  SphericalEkf plain(options);
  IteratedEkf iterated(options, options.Section<IteratedEkfOptions>());
  NoisyFlight a, b;
  UavState uav;
  uav.velocity = {15.0, 0.0, 0.0};
  ASSERT_TRUE(plain.Initialize(uav, a.Measure(uav), 420.0).ok());
  ASSERT_TRUE(iterated.Initialize(uav, b.Measure(uav), 420.0).ok());
  for (int k = 0; k < 500; ++k) {
    const UavMotion m{uav, Eigen::Vector3d(0.0, 1.0, 0.0), 0.02};
    ASSERT_TRUE(plain.Predict(m).ok());
    ASSERT_TRUE(iterated.Predict(m).ok());
    uav = PropagateUav(uav, m.acceleration, 0.02);
    ASSERT_TRUE(plain.Update(uav, a.Measure(uav)).ok());
    ASSERT_TRUE(iterated.Update(uav, b.Measure(uav)).ok());
    ASSERT_EQ(iterated.last_iterations(), 1);
    ASSERT_EQ(plain.Native().x, iterated.Native().x) << "step " << k;
    ASSERT_EQ(plain.Native().P, iterated.Native().P) << "step " << k;
  }
}

TEST(IteratedEkfTest, ReachesTheGaussNewtonFixedPoint) {
  EstimatorOptions options;
  options.propagator = PropagatorKind::kRk4;
  options.Section<IteratedEkfOptions>().max_iterations = 50;
  options.Section<IteratedEkfOptions>().range_tolerance = 1e-14;
  IteratedEkf ekf(options, options.Section<IteratedEkfOptions>());
  UavState uav;
  ASSERT_TRUE(StartWithCorrelation(ekf, uav));
  const NativeEstimate prior = ekf.Native();
  ASSERT_GT(std::abs(prior.P(0, 1)), 1e-3);
  const Eigen::Vector2d nu(0.02, -0.01);
  ASSERT_TRUE(ekf.Update(uav, {prior.x(1) + nu(0), prior.x(2) + nu(1)}).ok());
  const NativeEstimate posterior = ekf.Native();
  EXPECT_GE(ekf.last_iterations(), 3);
  EXPECT_LE(ekf.last_iterations(), 50);
  // Written out here: K at R_k of the posterior range, x+ = x- + K nu,
  // P+ in Joseph form with the same K and R_k.
  Eigen::Matrix<double, 2, 3> C;
  C << 0, 1, 0, 0, 0, 1;
  const Eigen::Matrix2d R = ekf.MeasurementCovariance(posterior.x(0));
  const Eigen::Matrix<double, 3, 2> K =
      prior.P * C.transpose() * (C * prior.P * C.transpose() + R).inverse();
  const Eigen::Vector3d x = prior.x + K * nu;
  const Eigen::Matrix3d I_KC = Eigen::Matrix3d::Identity() - K * C;
  const Eigen::Matrix3d P =
      I_KC * prior.P * I_KC.transpose() + K * R * K.transpose();
  EXPECT_LT((posterior.x - x).norm(), 1e-10 * x.norm());
  EXPECT_LT((posterior.P - P).norm(), 1e-9 * P.norm());
  EXPECT_TRUE(IsSpd(posterior.P));
  // The iterate moved: the plain EKF's R_k (at the prior range) differs.
  EXPECT_NE(ekf.MeasurementCovariance(prior.x(0))(0, 0), R(0, 0));
}

TEST(IteratedEkfTest, StopsAtTheStepLimit) {
  EstimatorOptions options;
  options.propagator = PropagatorKind::kRk4;
  options.Section<IteratedEkfOptions>().max_iterations = 2;
  options.Section<IteratedEkfOptions>().range_tolerance = 1e-300;
  IteratedEkf ekf(options, options.Section<IteratedEkfOptions>());
  UavState uav;
  ASSERT_TRUE(StartWithCorrelation(ekf, uav));
  const Eigen::Vector3d x = ekf.Native().x;
  ASSERT_TRUE(ekf.Update(uav, {x(1) + 0.02, x(2) - 0.01}).ok());
  EXPECT_EQ(ekf.last_iterations(), 2);
  EXPECT_EQ(ekf.name(), "iterated_ekf");
}

}  // namespace
}  // namespace avoidlab
