// The unscented Kalman filters: the scaled unscented transform (weights,
// exact mean and covariance for a linear map, the exact mean of a
// quadratic, angle-aware means across +-pi), the linear case where the
// spherical and inverse-depth UKFs equal a hand-written Kalman filter to
// 1e-10, invariance of the filters to a rotation of the scene that moves
// the azimuth across +-pi, and the Cartesian UKF tending to the Cartesian
// EKF as the covariance shrinks. The conformance suite covers the rest.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>

#include "avoidlab/estimators/cartesian_ekf.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/inverse_depth_model.h"
#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/estimators/unscented_kf.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {
namespace {

constexpr std::array<bool, 3> kNoAngles = {false, false, false};

Eigen::Matrix3d CorrelatedCovariance() {
  Eigen::Matrix3d P;
  P << 900.0, 0.8, -0.3,   //
      0.8, 0.004, 0.0005,  //
      -0.3, 0.0005, 0.003;
  return P;
}

TEST(UnscentedTransform, WeightsAndTheDefaultSpread) {
  const UnscentedWeights w = UnscentedWeights::Of(UkfOptions{});
  // alpha = 1, kappa = 0: n + lambda = 3, W0m = 0, W0c = 2 (beta = 2).
  EXPECT_DOUBLE_EQ(w.spread, std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(w.mean0, 0.0);
  EXPECT_DOUBLE_EQ(w.cov0, 2.0);
  for (const UkfOptions o :
       {UkfOptions{}, UkfOptions{0.3, 2.0, 0.0}, UkfOptions{0.8, 0.0, 2.0}}) {
    const UnscentedWeights v = UnscentedWeights::Of(o);
    double mean_sum = 0.0;
    for (int i = 0; i < kSigmaPoints; ++i) mean_sum += v.Mean(i);
    EXPECT_NEAR(mean_sum, 1.0, 1e-12) << "alpha " << o.alpha;
  }
}

// For any alpha, beta, kappa the points of N(x, P) give back x and P, and
// a linear map A x + b gives A x + b and A P A^T.
TEST(UnscentedTransform, IsExactForALinearMap) {
  const Eigen::Vector3d x(310.0, 0.4, -0.1);
  const Eigen::Matrix3d P = CorrelatedCovariance();
  Eigen::Matrix3d A;
  A << 1.0, 2.0, 0.0, -0.5, 1.0, 3.0, 0.1, 0.0, 1.0;
  const Eigen::Vector3d b(4.0, -1.0, 0.5);
  for (const UkfOptions o :
       {UkfOptions{}, UkfOptions{0.3, 2.0, 0.0}, UkfOptions{0.8, 0.5, 2.0}}) {
    const UnscentedWeights w = UnscentedWeights::Of(o);
    SigmaSet<3> points;
    ASSERT_TRUE(DrawSigmaPoints(x, P, w, points));
    const Eigen::Vector3d mean = AngleAwareMean<3>(points, w, kNoAngles);
    EXPECT_LT((mean - x).norm(), 1e-12 * x.norm());
    const Eigen::Matrix3d cov = CrossCovariance<3, 3>(
        points, mean, kNoAngles, points, mean, kNoAngles, w);
    // Only the covariance weight of the centre changes with beta, and the
    // centre's residual is zero.
    EXPECT_LT((cov - P).norm(), 1e-11 * P.norm()) << "alpha " << o.alpha;
    SigmaSet<3> mapped;
    for (int i = 0; i < kSigmaPoints; ++i) {
      mapped.col(i) = A * points.col(i) + b;
    }
    const Eigen::Vector3d y = AngleAwareMean<3>(mapped, w, kNoAngles);
    EXPECT_LT((y - (A * x + b)).norm(), 1e-11 * (A * x + b).norm());
    const Eigen::Matrix3d Py =
        CrossCovariance<3, 3>(mapped, y, kNoAngles, mapped, y, kNoAngles, w);
    const Eigen::Matrix3d expected = A * P * A.transpose();
    EXPECT_LT((Py - expected).norm(), 1e-11 * expected.norm());
  }
}

// Second-order accuracy of the mean: E[x^T M x] = mu^T M mu + tr(M P).
TEST(UnscentedTransform, GivesTheExactMeanOfAQuadratic) {
  const Eigen::Vector3d mu(2.0, -1.0, 0.5);
  Eigen::Matrix3d P;
  P << 2.0, 0.3, 0.1, 0.3, 1.0, -0.2, 0.1, -0.2, 0.5;
  Eigen::Matrix3d M;
  M << 1.0, 0.5, 0.0, 0.5, -2.0, 0.3, 0.0, 0.3, 4.0;
  const UnscentedWeights w = UnscentedWeights::Of(UkfOptions{});
  SigmaSet<3> points;
  ASSERT_TRUE(DrawSigmaPoints(mu, P, w, points));
  double mean = 0.0;
  for (int i = 0; i < kSigmaPoints; ++i) {
    const Eigen::Vector3d p = points.col(i);
    mean += w.Mean(i) * p.dot(M * p);
  }
  EXPECT_NEAR(mean, mu.dot(M * mu) + (M * P).trace(), 1e-12);
}

TEST(UnscentedTransform, AveragesAnglesAcrossPlusMinusPi) {
  // Points around pi - 0.05 with a spread of 0.3 rad straddle +-pi; their
  // mean must be the shifted mean of the same points around 0.
  const Eigen::Vector3d centre(300.0, std::numbers::pi - 0.05, 0.1);
  Eigen::Matrix3d P = Eigen::Vector3d(100.0, 0.09, 0.01).asDiagonal();
  const UnscentedWeights w = UnscentedWeights::Of(UkfOptions{});
  const std::array<bool, 3> angles = {false, true, false};
  SigmaSet<3> points;
  ASSERT_TRUE(DrawSigmaPoints(centre, P, w, points));
  bool straddles = false;
  for (int i = 0; i < kSigmaPoints; ++i) {
    straddles = straddles || points(1, i) > std::numbers::pi;
    points(1, i) = WrapAngle(points(1, i));
  }
  ASSERT_TRUE(straddles);
  const Eigen::Vector3d mean = AngleAwareMean<3>(points, w, angles);
  EXPECT_NEAR(mean(1), centre(1), 1e-12);
  const Eigen::Matrix3d cov =
      CrossCovariance<3, 3>(points, mean, angles, points, mean, angles, w);
  EXPECT_LT((cov - P).norm(), 1e-11 * P.norm());
}

// With the UAV at rest the relative dynamics vanish (eq 11 with v_rel = 0),
// so the UKF's time update is x, P + Q dt and its update is linear: the
// whole filter must be the Kalman filter written here, step for step.
template <class Ukf>
void ExpectKalmanFilter(
    const std::function<Eigen::Matrix3d(
        const Eigen::Vector3d&, const EstimatorOptions&)>& process_noise,
    int azimuth_index) {
  const EstimatorOptions options;
  Ukf ukf(options, options.Section<UkfOptions>());
  UavState uav;  // at rest at the origin
  const Eigen::Vector3d object(200.0, 120.0, -40.0);
  ASSERT_TRUE(ukf.Initialize(uav, {0.6, -0.15}, 300.0).ok());
  Eigen::Vector3d x = ukf.Native().x;
  Eigen::Matrix3d P = ukf.Native().P;
  Eigen::Matrix<double, 2, 3> H = Eigen::Matrix<double, 2, 3>::Zero();
  H(0, azimuth_index) = 1.0;
  H(1, azimuth_index + 1) = 1.0;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  constexpr double kDt = 0.02;
  for (int k = 0; k < 300; ++k) {
    ASSERT_TRUE(ukf.Predict({uav, Eigen::Vector3d::Zero(), kDt}).ok());
    P += process_noise(x, options) * kDt;
    const Eigen::Vector2d b = BearingOf<double>(object);
    const Bearing z{b(0) + noise(rng), b(1) + noise(rng)};
    ASSERT_TRUE(ukf.Update(uav, z).ok());
    const double range =
        ToSpherical(azimuth_index == 1 ? RelativeCoordinates::kSpherical
                                       : RelativeCoordinates::kInverseDepth,
                    x)(0);
    const Eigen::Matrix2d S =
        H * P * H.transpose() + ukf.MeasurementCovariance(range);
    const Eigen::Matrix<double, 3, 2> K = P * H.transpose() * S.inverse();
    const Eigen::Vector2d nu(WrapAngle(z.azimuth - x(azimuth_index)),
                             z.elevation - x(azimuth_index + 1));
    x += K * nu;
    P = ((Eigen::Matrix3d::Identity() - K * H) * P).eval();
    P = 0.5 * (P + P.transpose()).eval();
    const NativeEstimate e = ukf.Native();
    ASSERT_LT((e.x - x).norm(), 1e-10 * x.norm()) << "step " << k;
    ASSERT_LT((e.P - P).norm(), 1e-10 * P.norm()) << "step " << k;
    ASSERT_LT((ukf.LastInnovation().S - S).norm(), 1e-10 * S.norm());
  }
}

TEST(UnscentedKf, SphericalLinearCaseIsTheKalmanFilter) {
  ExpectKalmanFilter<SphericalUkf>(
      [](const Eigen::Vector3d&, const EstimatorOptions& o) {
        return Eigen::Matrix3d(
            Eigen::Vector3d(o.q_range, o.q_azimuth, o.q_elevation)
                .asDiagonal());
      },
      1);
}

TEST(UnscentedKf, InverseDepthLinearCaseIsTheKalmanFilter) {
  ExpectKalmanFilter<InverseDepthUkf>(
      [](const Eigen::Vector3d& x, const EstimatorOptions& o) {
        // eq 30 mapped by G = d(theta, phi, rho)/d(r, theta, phi).
        const Eigen::Matrix3d G =
            SphericalToInverseDepthJacobian(InverseDepthToSpherical(x));
        const Eigen::Matrix3d Q =
            G *
            Eigen::Vector3d(o.q_range, o.q_azimuth, o.q_elevation)
                .asDiagonal() *
            G.transpose();
        return Eigen::Matrix3d(0.5 * (Q + Q.transpose()));
      },
      0);
}

// The same flight in a scene turned by pi about the vertical: every
// azimuth moves by pi (across the +-pi cut), the sigma points straddle it,
// and the filter must not notice.
template <class Ukf>
void ExpectRotationInvariance() {
  Ukf a{EstimatorBeliefs{}, UkfOptions{}}, b{EstimatorBeliefs{}, UkfOptions{}};
  const Eigen::Matrix3d turn =
      Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();  // pi about z
  const Eigen::Vector3d object(-300.0, 10.0, -30.0);  // azimuth near pi
  UavState ua, ub;
  ua.velocity = {-15.0, 1.0, 0.0};
  ub.velocity = turn * ua.velocity;
  auto bearing = [](const UavState& u, const Eigen::Vector3d& o) {
    const Eigen::Vector2d v =
        BearingOf<double>(Eigen::Vector3d(o - u.position));
    return Bearing{v(0), v(1)};
  };
  ASSERT_TRUE(a.Initialize(ua, bearing(ua, object), 250.0).ok());
  ASSERT_TRUE(b.Initialize(ub, bearing(ub, turn * object), 250.0).ok());
  for (int k = 0; k < 500; ++k) {
    const Eigen::Vector3d acc(0.0, 3.0 * std::sin(0.05 * k), 0.0);
    const Status sa = a.Predict({ua, acc, 0.02});
    ASSERT_TRUE(sa.ok()) << "step " << k << ": " << sa.reason();
    ASSERT_TRUE(b.Predict({ub, turn * acc, 0.02}).ok());
    ua = PropagateUav(ua, acc, 0.02);
    ub = PropagateUav(ub, turn * acc, 0.02);
    ASSERT_TRUE(a.Update(ua, bearing(ua, object)).ok());
    ASSERT_TRUE(b.Update(ub, bearing(ub, turn * object)).ok());
    const Eigen::Vector3d pa = a.InertialPosition(ua);
    const Eigen::Vector3d pb = turn * b.InertialPosition(ub);
    ASSERT_LT((pa - pb).norm(), 1e-6 * pa.norm()) << "step " << k;
  }
}

TEST(UnscentedKf, SphericalIsInvariantToTurningTheSceneAcrossPi) {
  ExpectRotationInvariance<SphericalUkf>();
}
TEST(UnscentedKf, InverseDepthIsInvariantToTurningTheSceneAcrossPi) {
  ExpectRotationInvariance<InverseDepthUkf>();
}

// As P shrinks the unscented update of the nonlinear bearing tends to the
// EKF's linearised one (the difference is second order in the spread).
TEST(UnscentedKf, CartesianTendsToTheEkfForASmallCovariance) {
  double previous = 1.0;
  for (const double scale : {1e-2, 1e-4, 1e-6}) {
    EstimatorOptions options;
    options.e_r_fraction *= scale;
    options.a2 *= scale * scale;
    options.a3 *= scale * scale;
    CartesianUkf ukf(options, {}, {});
    CartesianEkf ekf(options, {});
    UavState uav;
    uav.velocity = {15.0, 0.0, 0.0};
    const Bearing first{0.4, -0.1};
    ASSERT_TRUE(ukf.Initialize(uav, first, 300.0).ok());
    ASSERT_TRUE(ekf.Initialize(uav, first, 300.0).ok());
    ASSERT_LT((ukf.Native().P - ekf.Native().P).norm(),
              1e-12 * ekf.Native().P.norm());
    const Bearing z{0.4 + 0.5 * scale, -0.1 - 0.3 * scale};
    ASSERT_TRUE(ukf.Update(uav, z).ok());
    ASSERT_TRUE(ekf.Update(uav, z).ok());
    const double dx =
        (ukf.Native().x - ekf.Native().x).norm() /
        (ekf.Native().x - Eigen::Vector3d(SphericalToCartesian<double>(
                              Eigen::Vector3d(300.0, 0.4, -0.1))))
            .norm();
    const double dP =
        (ukf.Native().P - ekf.Native().P).norm() / ekf.Native().P.norm();
    EXPECT_LT(dP, 10.0 * scale) << "scale " << scale;
    EXPECT_LT(dx, previous) << "scale " << scale;
    previous = dx;
  }
  EXPECT_LT(previous, 1e-4);
}

TEST(UnscentedKf, FailuresComeBackAsStatus) {
  // A tight prior, so the sigma points stay near the line of sight: with
  // the paper's wide angle prior their mean range never reaches zero.
  EstimatorOptions options;
  options.a2 = options.a3 = 1e-8;
  options.e_r_fraction = 1e-3;
  options.q_range = options.q_azimuth = options.q_elevation = 0.0;
  SphericalUkf ukf(options, {});
  UavState uav;
  EXPECT_EQ(ukf.Predict({uav, Eigen::Vector3d::Zero(), 0.02}).code(),
            FailureCode::kInvalidState);
  EXPECT_EQ(ukf.Initialize(uav, {std::nan(""), 0.0}, 300.0).code(),
            FailureCode::kNonFinite);
  EXPECT_EQ(ukf.Initialize(uav, {0.1, 0.0}, 0.01).code(),
            FailureCode::kRangeBelowMinimum);
  ASSERT_TRUE(ukf.Initialize(uav, {0.1, 0.0}, 300.0).ok());
  EXPECT_EQ(ukf.Update(uav, {0.1, std::nan("")}).code(),
            FailureCode::kNonFinite);
  // Flying through the object: the mean range goes below min_range, a
  // Status, never an abort.
  uav.velocity = 300.0 * Eigen::Vector3d(std::cos(0.1), std::sin(0.1), 0.0);
  Status s = Status::Ok();
  for (int k = 0; k < 200 && s.ok(); ++k) {
    s = ukf.Predict({uav, Eigen::Vector3d::Zero(), 0.02});
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.02);
  }
  EXPECT_FALSE(s.ok());
  EXPECT_FALSE(s.reason().empty());
}

TEST(UnscentedKf, NamesMatchTheRegistry) {
  for (const std::string_view name :
       {"ukf_spherical", "ukf_inverse_depth", "ukf_cartesian"}) {
    const auto e = MakeEstimator(name, EstimatorOptions{});
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->name(), name);
  }
}

}  // namespace
}  // namespace avoidlab
