// The Cartesian EKF (issue 3, section 2): options, the bearing Jacobian
// against central differences, the P0 mapping, the update against a
// hand-written Kalman filter, the wrapped azimuth innovation, noise-free
// convergence with parallax, covariance health under noise,
// re-initialisation and the agreement of the inertial and relative frames.

#include "avoidlab/estimators/cartesian_ekf.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include "avoidlab/estimators/bearing_jacobian.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"
#include "avoidlab/testing/central_differences.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using namespace testing_support;

constexpr double kDeg = std::numbers::pi / 180.0;

// d(eq 7)/d(r, theta, phi) by central differences.
Eigen::Matrix3d NumericSphericalToCartesianJacobian(const Eigen::Vector3d& s) {
  return CentralDifferenceJacobian(
      [](const Eigen::Vector3d& p) { return SphericalToCartesian<double>(p); },
      s, Eigen::Vector3d(1e-6 * s(0), 1e-6, 1e-6));
}

// P0 of eq 19 for e_R, in (r, theta, phi).
Eigen::Matrix3d SphericalPrior(const EstimatorOptions& o, double e_r) {
  const double angle = o.m0 * o.width_of_view_rad() / 100.0;
  return Eigen::Vector3d(o.a1 * e_r * e_r, o.a2 * angle * angle,
                         o.a3 * angle * angle)
      .asDiagonal();
}

CartesianEkfOptions WithFrame(CartesianFrame frame, double q_position = 0.01) {
  CartesianEkfOptions options;
  options.frame = frame;
  options.q_position = q_position;
  return options;
}

// ---------------------------------------------------------------- options

TEST(CartesianEkfOptionsTest, DefaultsAreValid) {
  EXPECT_TRUE(CartesianEkfOptions().Validate().ok());
  EXPECT_TRUE(EstimatorOptions().Validate().ok());
  EXPECT_EQ(CartesianEkfOptions().frame, CartesianFrame::kInertial);
}

TEST(CartesianEkfOptionsTest, OutOfRangeValuesNameTheKeyAndRange) {
  struct Case {
    void (*set)(CartesianEkfOptions&);
    const char* key;
    const char* range;
  };
  const Case cases[] = {
      {[](CartesianEkfOptions& o) { o.q_position = -1e-3; },
       "estimator.cartesian.q_position", "[0, inf)"},
      {[](CartesianEkfOptions& o) { o.q_position = std::nan(""); },
       "estimator.cartesian.q_position", "NaN"},
      {[](CartesianEkfOptions& o) { o.frame = static_cast<CartesianFrame>(7); },
       "estimator.cartesian.frame", "invalid choice"},
  };
  for (const Case& c : cases) {
    CartesianEkfOptions options;
    c.set(options);
    const Status s = options.Validate();
    ASSERT_FALSE(s.ok()) << c.key;
    EXPECT_TRUE(Contains(s.reason(), c.key));
    EXPECT_TRUE(Contains(s.reason(), c.range));
    // The same key path through the whole [estimator] section.
    EstimatorOptions all;
    all.Section<CartesianEkfOptions>() = options;
    const Status t = all.Validate();
    ASSERT_FALSE(t.ok()) << c.key;
    EXPECT_TRUE(Contains(t.reason(), c.key));
  }
}

TEST(CartesianEkfOptionsTest, DescribesEveryFieldAndTheTunables) {
  CartesianEkfOptions options;
  FieldCollector c;
  options.DescribeFields(c);
  EXPECT_EQ(c.all, (std::set<std::string>{"frame", "q_position"}));
  EXPECT_EQ(c.tunable, (std::set<std::string>{"q_position"}));
}

// -------------------------------------------------------- bearing Jacobian

TEST(BearingJacobianTest, MatchesCentralDifferencesAwayFromThePoles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> azimuth(-std::numbers::pi,
                                                 std::numbers::pi);
  std::uniform_real_distribution<double> elevation(-80.0 * kDeg, 80.0 * kDeg);
  std::uniform_real_distribution<double> log_range(0.0, 3.0);  // 1 m .. 1 km
  for (int trial = 0; trial < 2000; ++trial) {
    const double r = std::pow(10.0, log_range(rng));
    const Eigen::Vector3d d = SphericalToCartesian<double>(
        Eigen::Vector3d(r, azimuth(rng), elevation(rng)));
    const Eigen::Matrix<double, 2, 3> H = BearingJacobian<double>(d);
    // Step 1e-5 r: truncation ~ (h/r)^2 and rounding ~ eps r/h, both
    // ~1e-10 relative to |H| ~ 1/r.
    const double h = 1e-5 * r;
    const Eigen::Matrix<double, 2, 3> H_num = CentralDifferenceJacobian(
        [](const Eigen::Vector3d& p) { return BearingOf<double>(p); }, d,
        Eigen::Vector3d::Constant(h),
        [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
          Eigen::Vector2d diff = a - b;
          diff(0) = WrapAngle(diff(0));  // the +-pi cut
          return diff;
        });
    ASSERT_LT((H - H_num).norm(), 1e-7 * H.norm())
        << "at d = " << d.transpose() << "\n"
        << H << "\nvs\n"
        << H_num;
    // docs/NOTES.md §5: both rows are orthogonal to the line of sight.
    ASSERT_LT((H * d).norm(), 1e-12 * H.norm() * r);
  }
}

// ------------------------------------------------------- P0 and R_k beliefs

TEST(CartesianEkfTest, InitializeMapsTheSphericalPriorIntoCartesian) {
  EstimatorOptions options;
  options.a1 = 1.5;
  options.a2 = 2.5;
  options.a3 = 3.5;
  options.e_r_fraction = 0.4;
  options.m0 = 10.0;
  options.width_of_view_deg = 90.0;
  for (CartesianFrame frame :
       {CartesianFrame::kInertial, CartesianFrame::kRelative}) {
    options.Section<CartesianEkfOptions>().frame = frame;
    CartesianEkf ekf(options, options.Section<CartesianEkfOptions>());
    UavState uav = StraightStart();
    uav.position = Eigen::Vector3d(10.0, -20.0, 5.0);
    const Bearing first{2.1, -0.35};
    ASSERT_TRUE(ekf.Initialize(uav, first, 300.0).ok());
    // eq 18 in Cartesian form: 300 m along the first bearing.
    const Eigen::Vector3d s(300.0, first.azimuth, first.elevation);
    const Eigen::Vector3d relative = SphericalToCartesian<double>(s);
    EXPECT_LT((ekf.InertialPosition(uav) - (uav.position + relative)).norm(),
              1e-12);
    const NativeEstimate n = ekf.Native();
    if (frame == CartesianFrame::kRelative) {
      EXPECT_LT((n.x - relative).norm(), 1e-12);
    } else {
      EXPECT_LT((n.x - (uav.position + relative)).norm(), 1e-12);
    }
    // J P0 J^T with e_R = 0.4 * 300 and a central-difference J.
    const Eigen::Matrix3d J = NumericSphericalToCartesianJacobian(s);
    const Eigen::Matrix3d expected =
        J * SphericalPrior(options, 0.4 * 300.0) * J.transpose();
    EXPECT_LT((n.P - expected).norm(), 1e-7 * expected.norm())
        << n.P << "\nvs\n"
        << expected;
    EXPECT_TRUE(IsSpd(n.P));
    EXPECT_EQ(n.P, ekf.InitialCovariance(relative));
    EXPECT_EQ(ekf.InertialCovariance(uav), n.P);
  }
}

TEST(CartesianEkfTest, MeasurementCovarianceUsesTheFiltersOwnModel) {
  EstimatorOptions options;
  options.m0 = 15.0;
  options.delta = 0.98;
  options.width_of_view_deg = 60.0;
  CartesianEkf ekf(options, options.Section<CartesianEkfOptions>());
  const double sigma =
      BearingNoiseSigma(123.0, 15.0, 0.98, std::numbers::pi / 3.0);
  const Eigen::Matrix2d R = ekf.MeasurementCovariance(123.0);
  EXPECT_NEAR(R(0, 0), sigma * sigma, 1e-15);
  EXPECT_NEAR(R(1, 1), sigma * sigma, 1e-15);
  EXPECT_EQ(R(0, 1), 0.0);
  EXPECT_EQ(R(1, 0), 0.0);
}

TEST(CartesianEkfTest, CallsBeforeInitializeFail) {
  CartesianEkf ekf({}, {});
  EXPECT_EQ(ekf.name(), "cartesian_ekf");
  EXPECT_FALSE(
      ekf.Predict({StraightStart(), Eigen::Vector3d::Zero(), kDt}).ok());
  EXPECT_FALSE(ekf.Update(StraightStart(), {0.0, 0.0}).ok());
  EXPECT_FALSE(
      ekf.Reinitialize(StraightStart(), Eigen::Vector3d(100, 0, 0)).ok());
}

TEST(CartesianEkfTest, BadInputsAreReportedAndLeaveTheStateUnchanged) {
  CartesianEkf ekf({}, {});
  UavState uav = StraightStart();
  EXPECT_FALSE(ekf.Initialize(uav, {std::nan(""), 0.0}, 300.0).ok());
  const Status guess = ekf.Initialize(uav, {0.1, 0.0}, 0.05);
  ASSERT_FALSE(guess.ok());
  EXPECT_TRUE(Contains(guess.reason(), "below min_range"));
  ASSERT_TRUE(ekf.Initialize(uav, {0.1, 0.05}, 300.0).ok());
  const NativeEstimate before = ekf.Native();
  EXPECT_FALSE(ekf.Update(uav, {0.1, std::nan("")}).ok());
  EXPECT_FALSE(ekf.Predict({uav, Eigen::Vector3d::Zero(), -kDt}).ok());
  EXPECT_FALSE(ekf.Reinitialize(uav, uav.position).ok());
  EXPECT_EQ(ekf.Native().x, before.x);
  EXPECT_EQ(ekf.Native().P, before.P);
}

TEST(CartesianEkfTest, RangeBelowMinRangeIsReportedWithItsValue) {
  // Head on at 15 m/s from 1 m: after 0.04 s the range is 0.4 m < 0.5 m.
  for (CartesianFrame frame :
       {CartesianFrame::kInertial, CartesianFrame::kRelative}) {
    EstimatorOptions options;
    options.Section<CartesianEkfOptions>() = WithFrame(frame);
    options.min_range = 0.5;
    CartesianEkf ekf(options, options.Section<CartesianEkfOptions>());
    UavState uav = StraightStart();
    ASSERT_TRUE(ekf.Initialize(uav, {0.0, 0.0}, 1.0).ok());
    const NativeEstimate before = ekf.Native();
    const Status s = ekf.Predict({uav, Eigen::Vector3d::Zero(), 0.04});
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(Contains(s.reason(), "range estimate 0.")) << s.reason();
    EXPECT_TRUE(Contains(s.reason(), "min_range 0.5")) << s.reason();
    // The failed step leaves the last good state in place.
    EXPECT_EQ(ekf.Native().x, before.x);
    EXPECT_EQ(ekf.Native().P, before.P);
  }
}

// ------------------------------------------------------------ time update

TEST(CartesianEkfTest, PredictIsExactForTheKnownUavMotion) {
  const Eigen::Vector3d object(250.0, 40.0, -30.0);
  const Eigen::Vector3d a(0.0, 6.0, -3.0);
  const double dt = 0.3;
  for (CartesianFrame frame :
       {CartesianFrame::kInertial, CartesianFrame::kRelative}) {
    CartesianEkf ekf({}, WithFrame(frame, 0.05));
    UavState uav = StraightStart();
    uav.velocity.y() = 2.0;
    ASSERT_TRUE(ekf.Initialize(uav, TrueBearing(object, uav), 280.0).ok());
    const NativeEstimate before = ekf.Native();
    const Eigen::Vector3d inertial_before = ekf.InertialPosition(uav);
    ASSERT_TRUE(ekf.Predict({uav, a, dt}).ok());
    const UavState next = PropagateUav(uav, a, dt);
    // The obstacle stays where it was in F_I, whatever the frame.
    EXPECT_LT((ekf.InertialPosition(next) - inertial_before).norm(), 1e-12);
    // P' = Q with the identity transition: P + q dt I.
    const Eigen::Matrix3d expected =
        before.P + 0.05 * dt * Eigen::Matrix3d::Identity();
    EXPECT_LT((ekf.Native().P - expected).norm(), 1e-14 * expected.norm());
  }
}

// ------------------------------------------------------ measurement update

class CartesianEkfFrameTest : public ::testing::TestWithParam<CartesianFrame> {
};

INSTANTIATE_TEST_SUITE_P(
    Frames, CartesianEkfFrameTest,
    ::testing::Values(CartesianFrame::kInertial, CartesianFrame::kRelative),
    [](const ::testing::TestParamInfo<CartesianFrame>& info) {
      return std::string(kCartesianFrameNames[static_cast<int>(info.param)]);
    });

TEST_P(CartesianEkfFrameTest, SingleUpdateMatchesHandWrittenKalmanUpdate) {
  // Build a full (correlated) P with a few manoeuvring steps, then compare
  // one more update against K = P H^T (H P H^T + R)^-1, x + K nu,
  // P = (I - K H) P, written independently. H is the bearing Jacobian
  // (checked above against central differences) at the prior estimate.
  const Eigen::Vector3d object(300.0, 40.0, -25.0);
  CartesianEkf ekf({}, WithFrame(GetParam()));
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
  const Eigen::Vector3d d = GetParam() == CartesianFrame::kRelative
                                ? Eigen::Vector3d(prior.x)
                                : Eigen::Vector3d(prior.x - uav.position);
  const Bearing z{TrueBearing(object, uav).azimuth + 0.01,
                  TrueBearing(object, uav).elevation - 0.02};
  const double rho = std::hypot(d.x(), d.y());
  const double r = d.norm();
  Eigen::Matrix<double, 2, 3> H;
  H << -d.y() / (rho * rho), d.x() / (rho * rho), 0.0,  //
      -d.x() * d.z() / (rho * r * r), -d.y() * d.z() / (rho * r * r),
      rho / (r * r);
  const double sigma = BearingNoiseSigma(r, 20.0, 0.99, kWidthOfViewRad);
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sigma * sigma;
  const Eigen::Matrix<double, 3, 2> K =
      prior.P * H.transpose() * (H * prior.P * H.transpose() + R).inverse();
  const Eigen::Vector2d nu(z.azimuth - std::atan2(d.y(), d.x()),
                           z.elevation - std::atan2(d.z(), rho));
  const Eigen::Vector3d x_expected = prior.x + K * nu;
  const Eigen::Matrix3d P_expected =
      (Eigen::Matrix3d::Identity() - K * H) * prior.P;

  ASSERT_TRUE(ekf.Update(uav, z).ok());
  const NativeEstimate post = ekf.Native();
  EXPECT_LT((post.x - x_expected).norm(), 1e-10 * x_expected.norm())
      << post.x.transpose() << "\nvs\n"
      << x_expected.transpose();
  EXPECT_LT((post.P - P_expected).norm(), 1e-10 * P_expected.norm())
      << post.P << "\nvs\n"
      << P_expected;
  // The update must have moved the estimate and shrunk P.
  EXPECT_GT((post.x - prior.x).norm(), 1e-3);
  EXPECT_LT(post.P.trace(), prior.P.trace());
}

TEST_P(CartesianEkfFrameTest, AzimuthInnovationIsWrapped) {
  // Object behind the UAV across the +-pi cut: the estimate at -179 deg and
  // the measurement at +179 deg are 2 deg apart, not 358 deg. The update
  // must equal the one with the same measurement written as -181 deg.
  UavState uav;
  CartesianEkf a({}, WithFrame(GetParam())), b({}, WithFrame(GetParam()));
  ASSERT_TRUE(a.Initialize(uav, {-179.0 * kDeg, 0.0}, 100.0).ok());
  ASSERT_TRUE(b.Initialize(uav, {-179.0 * kDeg, 0.0}, 100.0).ok());
  const Eigen::Vector3d before = a.InertialPosition(uav);
  ASSERT_TRUE(a.Update(uav, {179.0 * kDeg, 0.0}).ok());
  ASSERT_TRUE(b.Update(uav, {-181.0 * kDeg, 0.0}).ok());
  EXPECT_LT((a.InertialPosition(uav) - b.InertialPosition(uav)).norm(),
            1e-12 * before.norm());
  // The estimate crossed the cut towards +179 deg, and moved less than the
  // 2 deg arc at 100 m (3.5 m).
  const Eigen::Vector2d bearing =
      BearingOf<double>(Eigen::Vector3d(a.InertialPosition(uav)));
  EXPECT_GT(std::abs(bearing(0)), 179.0 * kDeg) << bearing(0);
  EXPECT_GT(bearing(0), 0.0) << "did not cross the cut: " << bearing(0);
  EXPECT_LT((a.InertialPosition(uav) - before).norm(), 3.5);
}

// ------------------------------------------------------------ convergence

// A 30 s flight with parallax from the origin: 10 s straight at 15 m/s,
// then a lateral weave (+-4 m/s^2 in y, -+2 m/s^2 in z, switching every
// 2.5 s).
Eigen::Vector3d WeaveAcceleration(double t) {
  if (t < 10.0) return Eigen::Vector3d::Zero();
  const bool first_half = std::fmod(t - 10.0, 5.0) < 2.5;
  return first_half ? Eigen::Vector3d(0.0, 4.0, -2.0)
                    : Eigen::Vector3d(0.0, -4.0, 2.0);
}

TEST_P(CartesianEkfFrameTest, NoiseFreeBearingsWithParallaxConverge) {
  // Obstacle ~300 m away, off to the side so that the straight leg already
  // has some parallax; range guess 40 % too long; exact bearings.
  //
  // Tolerance. With exact bearings the only fixed point of the update is
  // an estimate on every later line of sight, i.e. the truth; what is left
  // is the linearisation error of the first, large corrections (H taken
  // ~120 m off the truth), which decays as P shrinks. Measured (default
  // q_position): 0.99 m after the 10 s straight leg (the obstacle sits 32 deg
  // off the track, so it has parallax), then 0.22, 0.058, 0.030 and
  // 0.022 m at 15, 20, 25 and 30 s; q_position 0 or 0.1 changes the last
  // figure by < 15 %. (For comparison the linear prediction
  // e_k = P_k P_0^-1 e_0 of an exact linear problem is ~1e-3 m: the residual
  // is nonlinear, not a lack of information.) 0.25 m keeps a margin of ~10
  // over the measurement and sits well inside the filter's own largest
  // 1-sigma (~0.9 m); a filter that mis-uses parallax (wrong H, no
  // cross-covariance, unwrapped innovation) keeps tens of metres of range
  // error.
  const Eigen::Vector3d object(240.0, 150.0, -60.0);  // 289 m
  UavState uav = StraightStart();
  CartesianEkf ekf({}, WithFrame(GetParam()));
  ASSERT_TRUE(
      ekf.Initialize(uav, TrueBearing(object, uav), 1.4 * object.norm()).ok());
  const int steps = static_cast<int>(std::lround(30.0 / kDt));
  double error_at_10s = 0.0;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d a = WeaveAcceleration(k * kDt);
    ASSERT_TRUE(ekf.Predict({uav, a, kDt}).ok());
    uav = PropagateUav(uav, a, kDt);
    ASSERT_TRUE(ekf.Update(uav, TrueBearing(object, uav)).ok());
    if (k + 1 == static_cast<int>(std::lround(10.0 / kDt))) {
      error_at_10s = (ekf.InertialPosition(uav) - object).norm();
    }
  }
  const double error = (ekf.InertialPosition(uav) - object).norm();
  const Eigen::Matrix3d P = ekf.Native().P;
  const double sigma_max =
      std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(P)
                    .eigenvalues()
                    .maxCoeff());
  std::printf(
      "  error after 10 s straight %.3g m, after 20 s weave %.3g m "
      "(largest sigma %.3g m, range %.3g m)\n",
      error_at_10s, error, sigma_max, (object - uav.position).norm());
  EXPECT_LT(error, 0.25);
  EXPECT_LT(error, error_at_10s);
  // Still beyond the obstacle: the weave kept the UAV clear of it.
  EXPECT_GT((object - uav.position).norm(), 50.0);
}

TEST_P(CartesianEkfFrameTest, CovarianceStaysSpdUnderNoisyBearings) {
  ASSERT_NO_FATAL_FAILURE(ExpectSpdUnderNoisyBearings([&] {
    return std::make_unique<CartesianEkf>(EstimatorBeliefs{},
                                          WithFrame(GetParam()));
  }));
}

// ---------------------------------------------------- re-initialisation

TEST_P(CartesianEkfFrameTest, ReinitializeReproducesTheInertialPoint) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-300.0, 300.0);
  EstimatorOptions options;
  options.Section<CartesianEkfOptions>() = WithFrame(GetParam());
  CartesianEkf ekf(options, options.Section<CartesianEkfOptions>());
  UavState uav = StraightStart();
  ASSERT_TRUE(ekf.Initialize(uav, {0.05, 0.02}, 350.0).ok());
  for (int trial = 0; trial < 100; ++trial) {
    uav.position = Eigen::Vector3d(coord(rng), coord(rng), coord(rng));
    uav.velocity = Eigen::Vector3d(12.0, coord(rng) / 60.0, coord(rng) / 60.0);
    const Eigen::Vector3d point(coord(rng), coord(rng), coord(rng));
    ASSERT_TRUE(ekf.Reinitialize(uav, point).ok());
    EXPECT_LT((ekf.InertialPosition(uav) - point).norm(), 1e-9);
    // Step 6: P0 mapped at the new point, with the e_R of Initialize
    // (0.5 * 350 m).
    const Eigen::Vector3d s =
        CartesianToSpherical<double>(Eigen::Vector3d(point - uav.position));
    const Eigen::Matrix3d J = NumericSphericalToCartesianJacobian(s);
    const Eigen::Matrix3d expected =
        J * SphericalPrior(options, 0.5 * 350.0) * J.transpose();
    EXPECT_LT((ekf.Native().P - expected).norm(), 1e-7 * expected.norm());
    EXPECT_TRUE(IsSpd(ekf.Native().P));
  }
}

// ------------------------------------------------ inertial vs relative frame

TEST(CartesianEkfTest, RelativeFrameGivesTheInertialFramesEstimate) {
  // Same noisy bearings, consistent UAV positions: the two frames are the
  // same filter written in two coordinates (the transition is a known
  // shift), so the inertial estimates and covariances agree up to the
  // rounding of the shifted state (~1e-13 relative per step).
  for (double q : {0.0, 0.01}) {
    std::mt19937 rng(42);
    std::normal_distribution<double> normal;
    const Eigen::Vector3d object(380.0, -45.0, 30.0);
    CartesianEkf inertial({}, WithFrame(CartesianFrame::kInertial, q));
    CartesianEkf relative({}, WithFrame(CartesianFrame::kRelative, q));
    UavState uav;
    uav.velocity = Eigen::Vector3d(15.0, 1.0, 0.5);
    auto measure = [&] {
      return NoisyBearing(object - uav.position, normal, rng);
    };
    const Bearing first = measure();
    ASSERT_TRUE(inertial.Initialize(uav, first, 300.0).ok());
    ASSERT_TRUE(relative.Initialize(uav, first, 300.0).ok());
    for (int k = 0; k < 1000; ++k) {
      const Eigen::Vector3d a = WeaveAcceleration(k * kDt);
      ASSERT_TRUE(inertial.Predict({uav, a, kDt}).ok());
      ASSERT_TRUE(relative.Predict({uav, a, kDt}).ok());
      uav = PropagateUav(uav, a, kDt);
      const Bearing z = measure();
      ASSERT_TRUE(inertial.Update(uav, z).ok());
      ASSERT_TRUE(relative.Update(uav, z).ok());
      const Eigen::Vector3d pi = inertial.InertialPosition(uav);
      const Eigen::Vector3d pr = relative.InertialPosition(uav);
      ASSERT_LT((pi - pr).norm(), 1e-9 * pi.norm())
          << "q " << q << " step " << k;
      const Eigen::Matrix3d Pi = inertial.InertialCovariance(uav);
      const Eigen::Matrix3d Pr = relative.InertialCovariance(uav);
      ASSERT_LT((Pi - Pr).norm(), 1e-9 * Pi.norm())
          << "q " << q << " step " << k;
      // Native states: the inertial point, and the relative vector.
      ASSERT_LT((relative.Native().x - (pi - uav.position)).norm(),
                1e-9 * pi.norm());
    }
  }
}

}  // namespace
}  // namespace avoidlab
