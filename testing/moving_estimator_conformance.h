#pragma once

// The conformance suite for estimators of a moving state (position and
// velocity, EstimatedState::kPositionVelocity), for any registered
// estimator, built-in or a plug-in: the registration's declared state, its
// measurement Jacobian against central differences, the prediction against
// its motion model, the covariance symmetric positive definite after every
// step of noisy flights, convergence on a moving object once the ownship
// manoeuvres, the native map of its own estimate, re-initialisation at an
// inertial point, the same draws for the same key, and one update against
// a Kalman (or unscented) update written here. Link avoidlab::testing and
// GTest::gtest_main, describe the estimator in a traits struct, and
// instantiate outside any namespace:
//
//   struct MyTrackerTraits {
//     using Estimator = MyTracker;                           // its class
//     static constexpr std::string_view kName = "my_tracker";  // registered
//     // The options it runs with, believing a constant bearing noise of
//     // sigma_deg.
//     static avoidlab::EstimatorOptions Options(double sigma_deg);
//     // The motion model it believes with those options.
//     static avoidlab::ObjectMotionModel Motion();
//     static constexpr avoidlab::testing_support::MovingUpdate kUpdate =
//         avoidlab::testing_support::MovingUpdate::kLinearised;
//   };
//   AVOIDLAB_MOVING_ESTIMATOR_CONFORMANCE(MyTracker, MyTrackerTraits);
//
// A traits struct T provides T::Estimator, T::kName, T::Options(sigma_deg),
// T::Motion() and T::kUpdate (MovingUpdate below), and optionally:
//   T::MeasurementJacobian(x, uav)  its own d(theta, phi)/dx (2x6) at
//                                native state x (skipped when absent);
//   T::Measure(x, uav)           the bearing h(x) of native state x, for a
//                                native state that is not the inertial
//                                [p; v] (the bearing of p - X when absent);
//   T::KalmanStepOptions(sigma_deg)  the options of the single-update and
//                                prediction checks, for an estimator that is
//                                one Kalman filter only in some
//                                configuration (a bank of one filter);
//   T::kConvergenceNoiseDeg      the bearing noise of the convergence flight
//                                (0: noise-free, the default), and
//   T::kConvergenceTolerance     its final position error bound in metres
//                                (1; the velocity bound is a twentieth);
//   T::kSpdRuns                  noisy flights of the SPD check (default 5).
// The prediction check reads the inertial estimate; the single-update check
// reads the native x and P, with T::Measure when the native state is not
// the inertial [p; v].

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <string_view>

#include "avoidlab/estimators/bearing_jacobian.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/object_motion.h"
#include "avoidlab/plant/uav.h"
#include "avoidlab/testing/central_differences.h"
#include "avoidlab/testing/conformance_flight.h"

namespace avoidlab::testing_support {

// How an estimator's measurement update is checked against one written
// here.
enum class MovingUpdate {
  kLinearised,  // the EKF update with H at the prior (Joseph or not)
  kUnscented,   // the scaled unscented update of the default weights
  kSampled,     // a weighted sample: no Kalman step to any tolerance
};

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

template <class T>
EstimatorOptions MovingKalmanStepOptions(double sigma_deg) {
  if constexpr (requires { T::KalmanStepOptions(sigma_deg); }) {
    return T::KalmanStepOptions(sigma_deg);
  } else {
    return T::Options(sigma_deg);
  }
}

template <class T>
constexpr double ConvergenceNoiseDeg() {
  if constexpr (requires { T::kConvergenceNoiseDeg; }) {
    return T::kConvergenceNoiseDeg;
  } else {
    return 0.0;
  }
}

template <class T>
constexpr double ConvergenceTolerance() {
  if constexpr (requires { T::kConvergenceTolerance; }) {
    return T::kConvergenceTolerance;
  } else {
    return 1.0;
  }
}

template <class T>
constexpr int MovingSpdRuns() {
  if constexpr (requires { T::kSpdRuns; }) {
    return T::kSpdRuns;
  } else {
    return 5;
  }
}

// The bearing of p - X and its Jacobian with respect to x = [p; v].
inline Eigen::Vector2d MovingMeasure(const Vector6& x, const UavState& uav) {
  return BearingOf<double>(Eigen::Vector3d(x.head<3>() - uav.position));
}
inline Eigen::Matrix<double, 2, 6> MovingMeasurementJacobian(
    const Vector6& x, const UavState& uav) {
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H.leftCols<3>() =
      BearingJacobian<double>(Eigen::Vector3d(x.head<3>() - uav.position));
  return H;
}

template <class T>
std::unique_ptr<Estimator> MakeMoving(const EstimatorOptions& options) {
  auto e = MakeEstimator(T::kName, options);
  EXPECT_NE(e, nullptr) << T::kName << " is not registered; registered: "
                        << RegisteredEstimatorList();
  return e;
}

template <class T>
class MovingEstimatorConformance : public ::testing::Test {};
TYPED_TEST_SUITE_P(MovingEstimatorConformance);

TYPED_TEST_P(MovingEstimatorConformance, DeclaresAMovingState) {
  using T = TypeParam;
  const EstimatorRegistration* registration = FindEstimator(T::kName);
  ASSERT_NE(registration, nullptr) << T::kName;
  EXPECT_EQ(registration->state, EstimatedState::kPositionVelocity);
  EXPECT_EQ(registration->native_components.size(), 6u);
  EXPECT_FALSE(registration->description.empty());
  const auto e = MakeMoving<T>(T::Options(0.5));
  ASSERT_NE(e, nullptr);
  EXPECT_NE(dynamic_cast<typename T::Estimator*>(e.get()), nullptr);
  EXPECT_EQ(e->state(), EstimatedState::kPositionVelocity);
  EXPECT_EQ(e->Native().x.size(), 6);
}

TYPED_TEST_P(MovingEstimatorConformance,
             MeasurementJacobianMatchesCentralDifferences) {
  using T = TypeParam;
  if constexpr (!requires(const Vector6& x, const UavState& u) {
                  T::MeasurementJacobian(x, u);
                }) {
    GTEST_SKIP() << T::kName << " declares no measurement Jacobian";
  } else {
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> coordinate(-900.0, 900.0);
    UavState uav;
    uav.position = {10.0, -20.0, -5.0};
    for (int trial = 0; trial < 50; ++trial) {
      Vector6 x;
      for (int i = 0; i < 6; ++i) x(i) = coordinate(rng);
      x(2) *= 0.2;  // away from the vertical
      const Eigen::Matrix<double, 2, 6> H = T::MeasurementJacobian(x, uav);
      Eigen::Matrix<double, 2, 6> numeric;
      for (int j = 0; j < 6; ++j) {
        const double h = 1e-4 * std::max(1.0, std::abs(x(j)));
        Vector6 up = x, down = x;
        up(j) += h;
        down(j) -= h;
        Eigen::Vector2d d;
        if constexpr (requires { T::Measure(up, uav); }) {
          d = T::Measure(up, uav) - T::Measure(down, uav);
        } else {
          d = MovingMeasure(up, uav) - MovingMeasure(down, uav);
        }
        d(0) = WrapAngle(d(0));
        numeric.col(j) = d / (2.0 * h);
      }
      EXPECT_LT((H - numeric).norm(), 1e-6 * std::max(1e-9, H.norm())) << trial;
    }
  }
}

// Predict alone moves the inertial estimate by the motion model:
// x' = F x, P' = F P F^T + Q exactly for a Kalman filter (a bank of them,
// whose mixture moments map linearly, and a filter in other coordinates
// whose maps are differentiated exactly: the chain rule makes it the same);
// the sample mean to its sampling error.
TYPED_TEST_P(MovingEstimatorConformance, PredictionFollowsTheMotionModel) {
  using T = TypeParam;
  const auto e = MakeMoving<T>(MovingKalmanStepOptions<T>(0.5));
  ASSERT_NE(e, nullptr);
  UavState uav;
  uav.velocity = {12.0, 1.0, -0.5};
  ASSERT_TRUE(e->Initialize(uav, {0.3, 0.05}, 400.0).ok());
  Vector6 x0;
  x0 << e->InertialPosition(uav), e->InertialVelocity(uav);
  const Matrix6 P0 = e->InertialStateCovariance(uav);
  const double dt = 2.0;
  const Eigen::Vector3d a(0.0, 1.0, 0.0);
  ASSERT_TRUE(e->Predict({uav, a, dt}).ok());
  const UavState after = PropagateUav(uav, a, dt);
  const Matrix6 F = T::Motion().Transition(dt);
  Vector6 x1;
  x1 << e->InertialPosition(after), e->InertialVelocity(after);
  const Matrix6 P1 = e->InertialStateCovariance(after);
  if constexpr (T::kUpdate == MovingUpdate::kSampled) {
    const double spread = std::sqrt(P0.topLeftCorner<3, 3>().trace());
    EXPECT_LT((x1 - F * x0).head<3>().norm(), 0.05 * spread);
  } else {
    const Matrix6 P = F * P0 * F.transpose() + T::Motion().Noise(dt);
    EXPECT_LT((x1 - F * x0).norm(), 1e-9 * x0.norm());
    EXPECT_LT((P1 - P).norm(), 1e-8 * P.norm());
  }
}

// 120 s at 0.1 s steps: 30 s straight at 15 m/s (the range unobservable),
// a 0.4 rad/s level turn for 6 s, then straight; the object about 650 m
// away at 5 m/s. Returns false (with a test failure) when a step fails.
struct MovingFlightResult {
  double position_error = 0.0;
  double velocity_error = 0.0;
};
template <class Check>
bool FlyManoeuvre(Estimator& e, double noise_rad, unsigned seed,
                  MovingFlightResult& result, Check&& each_step) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  UavState uav;
  uav.velocity = {15.0, 0.0, 0.0};
  Eigen::Vector3d p(600.0, 250.0, 20.0);
  const Eigen::Vector3d v(-4.0, -3.0, 0.0);
  auto measure = [&](const Eigen::Vector3d& relative) {
    return BearingFrom(relative, noise_rad * Eigen::Vector2d(n(rng), n(rng)));
  };
  const Status start = e.Initialize(uav, measure(p - uav.position),
                                    0.7 * (p - uav.position).norm());
  EXPECT_TRUE(start.ok()) << start.reason();
  if (!start.ok()) return false;
  const double dt = 0.1;
  for (int k = 1; k <= 1200; ++k) {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    if (k > 300 && k <= 360) {
      a = 0.4 * Eigen::Vector3d(-uav.velocity.y(), uav.velocity.x(), 0.0);
    }
    const Status predicted = e.Predict({uav, a, dt});
    EXPECT_TRUE(predicted.ok()) << k << ": " << predicted.reason();
    if (!predicted.ok()) return false;
    uav = PropagateUav(uav, a, dt);
    p += v * dt;
    const Status updated = e.Update(uav, measure(p - uav.position));
    EXPECT_TRUE(updated.ok()) << k << ": " << updated.reason();
    if (!updated.ok()) return false;
    if (!each_step(e, uav, k)) return false;
  }
  result.position_error = (e.InertialPosition(uav) - p).norm();
  result.velocity_error = (e.InertialVelocity(uav) - v).norm();
  return true;
}

TYPED_TEST_P(MovingEstimatorConformance,
             CovarianceSymmetricPositiveDefiniteEveryStep) {
  using T = TypeParam;
  constexpr double kDeg = std::numbers::pi / 180.0;
  for (int run = 0; run < MovingSpdRuns<T>(); ++run) {
    const auto e = MakeMoving<T>(T::Options(0.5));
    ASSERT_NE(e, nullptr);
    MovingFlightResult result;
    FlyManoeuvre(*e, 0.5 * kDeg, 100 + static_cast<unsigned>(run), result,
                 [&](const Estimator& f, const UavState& uav, int k) {
                   const NativeMatrix P = f.InertialStateCovariance(uav);
                   const bool ok = SymmetricPositiveDefinite(P);
                   EXPECT_TRUE(ok) << "run " << run << " step " << k;
                   return ok;
                 });
  }
}

TYPED_TEST_P(MovingEstimatorConformance, ConvergesAfterTheOwnshipManoeuvre) {
  using T = TypeParam;
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double noise = ConvergenceNoiseDeg<T>();
  const auto e = MakeMoving<T>(T::Options(std::max(noise, 0.01)));
  ASSERT_NE(e, nullptr);
  MovingFlightResult result;
  ASSERT_TRUE(FlyManoeuvre(
      *e, noise * kDeg, 7, result,
      [](const Estimator&, const UavState&, int) { return true; }));
  EXPECT_LT(result.position_error, ConvergenceTolerance<T>());
  EXPECT_LT(result.velocity_error, 0.05 * ConvergenceTolerance<T>());
}

// NativeOfState of its own inertial estimate is its native state; the
// estimate's own NativeError is zero.
TYPED_TEST_P(MovingEstimatorConformance, NativeStateIsItsOwnEstimate) {
  using T = TypeParam;
  const auto e = MakeMoving<T>(T::Options(0.5));
  ASSERT_NE(e, nullptr);
  UavState uav;
  uav.position = {5.0, -3.0, -40.0};
  uav.velocity = {14.0, 2.0, 0.0};
  ASSERT_TRUE(e->Initialize(uav, {-0.4, 0.1}, 350.0).ok());
  ASSERT_TRUE(e->Predict({uav, Eigen::Vector3d::Zero(), 0.5}).ok());
  uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.5);
  ASSERT_TRUE(e->Update(uav, {-0.41, 0.1}).ok());
  const NativeVector native =
      e->NativeOfState(uav, e->InertialPosition(uav), e->InertialVelocity(uav));
  ASSERT_EQ(native.size(), 6);
  EXPECT_LT((native - e->Native().x).norm(),
            1e-9 * std::max(1.0, native.norm()));
  EXPECT_LT(
      NativeError(*e, uav, e->InertialPosition(uav), e->InertialVelocity(uav))
          .norm(),
      1e-9 * std::max(1.0, native.norm()));
  const Matrix6 P = e->InertialStateCovariance(uav);
  EXPECT_LT((P.topLeftCorner<3, 3>() - e->InertialCovariance(uav)).norm(),
            1e-12 * P.norm());
  EXPECT_TRUE(e->LastInnovation().applied);
  EXPECT_TRUE(SymmetricPositiveDefinite(e->LastInnovation().S));
}

// Steps 5-6: a restart at a point keeps the point; a moving state's
// restart (Track::FinishPrerun's) keeps the position and velocity given.
TYPED_TEST_P(MovingEstimatorConformance,
             ReinitializationKeepsThePointAndTheVelocity) {
  using T = TypeParam;
  const auto e = MakeMoving<T>(T::Options(0.5));
  ASSERT_NE(e, nullptr);
  UavState uav;
  uav.velocity = {15.0, 0.0, 0.0};
  ASSERT_TRUE(e->Initialize(uav, {0.2, 0.0}, 300.0).ok());
  const Eigen::Vector3d point(250.0, -120.0, 15.0);
  ASSERT_TRUE(e->Reinitialize(uav, point).ok());
  EXPECT_LT((e->InertialPosition(uav) - point).norm(), 1e-6 * point.norm());
  EXPECT_TRUE(SymmetricPositiveDefinite(e->InertialStateCovariance(uav)));
  const Eigen::Vector3d velocity(-6.0, 4.0, 0.5);
  ASSERT_TRUE(e->ReinitializeState(uav, point, velocity).ok());
  EXPECT_LT((e->InertialPosition(uav) - point).norm(), 1e-6 * point.norm());
  EXPECT_LT((e->InertialVelocity(uav) - velocity).norm(),
            1e-6 * velocity.norm());
  EXPECT_TRUE(SymmetricPositiveDefinite(e->InertialStateCovariance(uav)));
}

// Two tracks with the same options and key given the same bearings agree
// to the bit (a randomised estimator draws from its key only).
TYPED_TEST_P(MovingEstimatorConformance, SameKeySameEstimate) {
  using T = TypeParam;
  EstimatorOptions options = T::Options(0.5);
  options.random_key = {11, 3, 1};
  const auto a = MakeMoving<T>(options);
  const auto b = MakeMoving<T>(options);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  MovingFlightResult ra, rb;
  constexpr double kDeg = std::numbers::pi / 180.0;
  ASSERT_TRUE(FlyManoeuvre(
      *a, 0.5 * kDeg, 5, ra,
      [](const Estimator&, const UavState&, int) { return true; }));
  ASSERT_TRUE(FlyManoeuvre(
      *b, 0.5 * kDeg, 5, rb,
      [](const Estimator&, const UavState&, int) { return true; }));
  EXPECT_EQ(a->Native().x, b->Native().x);
  EXPECT_EQ(a->Native().P, b->Native().P);
}

// One predict and one update against the filter written here from the
// native x, P before the update.
TYPED_TEST_P(MovingEstimatorConformance, SingleUpdateMatchesAHandWrittenOne) {
  using T = TypeParam;
  if constexpr (T::kUpdate == MovingUpdate::kSampled) {
    GTEST_SKIP() << T::kName << " is a weighted sample";
  } else {
    const double sigma_deg = 0.5;
    const auto e = MakeMoving<T>(MovingKalmanStepOptions<T>(sigma_deg));
    ASSERT_NE(e, nullptr);
    UavState uav;
    uav.velocity = {12.0, 1.0, -0.5};
    ASSERT_TRUE(e->Initialize(uav, {0.3, 0.05}, 400.0).ok());
    ASSERT_TRUE(e->Predict({uav, Eigen::Vector3d::Zero(), 0.1}).ok());
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.1);
    const Vector6 x = e->Native().x;
    const Matrix6 P = e->Native().P;
    const Bearing z{0.31, 0.045};
    ASSERT_TRUE(e->Update(uav, z).ok());
    const double sigma = sigma_deg * std::numbers::pi / 180.0;
    const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sigma * sigma;
    Eigen::Vector2d z_hat;
    Eigen::Matrix2d S;
    Eigen::Matrix<double, 6, 2> P_xz;
    if constexpr (T::kUpdate == MovingUpdate::kLinearised) {
      Eigen::Matrix<double, 2, 6> H;
      if constexpr (requires { T::Measure(x, uav); }) {
        H = T::MeasurementJacobian(x, uav);
        z_hat = T::Measure(x, uav);
      } else {
        H = MovingMeasurementJacobian(x, uav);
        z_hat = MovingMeasure(x, uav);
      }
      S = H * P * H.transpose() + R;
      P_xz = P * H.transpose();
    } else {
      // 13 points at x and x +- sqrt(6) L_i, mean weights 0 and 1/12,
      // covariance weights 2 and 1/12 (alpha 1, beta 2, kappa 0).
      const Matrix6 L = P.llt().matrixL();
      std::array<Vector6, 13> chi;
      chi[0] = x;
      for (int i = 0; i < 6; ++i) {
        chi[1 + i] = x + std::sqrt(6.0) * L.col(i);
        chi[7 + i] = x - std::sqrt(6.0) * L.col(i);
      }
      std::array<Eigen::Vector2d, 13> zs;
      for (int i = 0; i < 13; ++i) zs[i] = MovingMeasure(chi[i], uav);
      auto residual = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return Eigen::Vector2d(WrapAngle(a(0) - b(0)), a(1) - b(1));
      };
      z_hat = zs[0];
      for (int i = 1; i < 13; ++i) z_hat += residual(zs[i], zs[0]) / 12.0;
      z_hat(0) = WrapAngle(z_hat(0));
      S = R;
      P_xz.setZero();
      for (int i = 0; i < 13; ++i) {
        const double w = i == 0 ? 2.0 : 1.0 / 12.0;
        const Eigen::Vector2d dz = residual(zs[i], z_hat);
        S += w * dz * dz.transpose();
        P_xz += w * (chi[i] - x) * dz.transpose();
      }
    }
    const Eigen::Vector2d nu(WrapAngle(z.azimuth - z_hat(0)),
                             z.elevation - z_hat(1));
    const Eigen::Matrix<double, 6, 2> K = P_xz * S.inverse();
    const Vector6 x1 = x + K * nu;
    const Matrix6 P1 = P - K * S * K.transpose();
    EXPECT_LT((e->Native().x - x1).norm(), 1e-8 * x1.norm());
    EXPECT_LT((e->Native().P - P1).norm(), 1e-7 * P1.norm());
    EXPECT_LT((e->LastInnovation().nu - nu).norm(), 1e-10);
  }
}

struct MovingConformanceName {
  template <class T>
  static std::string GetName(int) {
    return std::string(T::kName);
  }
};

REGISTER_TYPED_TEST_SUITE_P(MovingEstimatorConformance, DeclaresAMovingState,
                            MeasurementJacobianMatchesCentralDifferences,
                            PredictionFollowsTheMotionModel,
                            CovarianceSymmetricPositiveDefiniteEveryStep,
                            ConvergesAfterTheOwnshipManoeuvre,
                            NativeStateIsItsOwnEstimate,
                            ReinitializationKeepsThePointAndTheVelocity,
                            SameKeySameEstimate,
                            SingleUpdateMatchesAHandWrittenOne);

}  // namespace avoidlab::testing_support

// Runs the suite on the estimators described by the traits structs `...`;
// `Prefix` names the instantiation (Prefix/MovingEstimatorConformance/
// <kName>.<check>). Use it outside any namespace.
#define AVOIDLAB_MOVING_ESTIMATOR_CONFORMANCE(Prefix, ...)              \
  namespace avoidlab::testing_support {                                 \
  using Prefix##MovingConformanceTypes = ::testing::Types<__VA_ARGS__>; \
  INSTANTIATE_TYPED_TEST_SUITE_P(Prefix, MovingEstimatorConformance,    \
                                 Prefix##MovingConformanceTypes,        \
                                 MovingConformanceName);                \
  }                                                                     \
  static_assert(true, "a semicolon after the macro")
