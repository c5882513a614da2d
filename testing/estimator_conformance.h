#pragma once

// The estimator conformance suite, for any estimator registered with
// avoidlab (built-in or a plug-in): its hand-written Jacobians against
// central differences, the covariance symmetric positive definite after
// every step of noisy flights, convergence with noise-free bearings and
// parallax, re-initialisation at an inertial point, the metrics seam
// (NativeOf, NativeError, the innovation report), and one measurement
// update against a Kalman update written here. Link avoidlab::testing and
// GTest::gtest_main, describe the estimator in a traits struct, and
// instantiate:
//
//   struct MyFilterTraits : avoidlab::testing_support::InertialPositionTraits {
//     using Estimator = MyFilter;                  // its class
//     static constexpr std::string_view kName = "my_filter";  // registered
//     static avoidlab::EstimatorOptions Options() { return {}; }
//     static constexpr bool kExactKalmanStep = false;
//     static constexpr int kSpdRuns = 20;
//   };
//   AVOIDLAB_ESTIMATOR_CONFORMANCE(MyFilter, MyFilterTraits);  // outside
//                                                   // any namespace
//
// A traits struct T provides:
//   T::Estimator, T::kName       the class and its registered name (the
//                                suite makes it through MakeEstimator);
//   T::Options()                 the options it runs with;
//   T::Measure(x, uav)           the bearing h(x) of native state x;
//   T::MeasurementJacobian(x, uav)  the estimator's own dh/dx (2x3);
//   T::DynamicsJacobianError(s, v_rel)  relative error of its own dynamics
//                                Jacobian at spherical state s against
//                                CentralDifferenceJacobian (0 for a static
//                                state);
//   T::NativeFromSpherical(s, uav)  the native state of spherical s;
//   T::kLinearisedUpdate         the update is the Kalman update with H at
//                                the prior (false: the unscented update of
//                                the default sigma points);
//   T::kExactKalmanStep          the update with a non-zero innovation
//                                equals that written here (false: only a
//                                zero innovation is compared, for updates
//                                that are not one Kalman step, e.g. an
//                                iterated or information-form one);
//   T::kSpdRuns                  noisy flights of the SPD check (1000
//                                steps each);
//   T::KalmanStepOptions()       optional: the options of the two checks
//                                against one Kalman step (the innovation
//                                report and the single update), for an
//                                estimator that is one Kalman filter only
//                                in some configuration (a bank of one
//                                filter); Options() when not given.
//   T::kSampled (optional)       the estimate is a weighted sample (a
//                                particle filter): an update is no Kalman
//                                step to any tolerance, so the single-update
//                                check is skipped (false when absent);
//   T::kNoiseFreeConvergence (optional)  false skips the convergence check
//                                on noise-free bearings, for an estimator
//                                whose likelihood makes noise-free bearings
//                                evidence of their own (true when absent;
//                                say why in the traits).
// The suite registers nothing: register the estimator first (a test main,
// or a static initialiser in the test file).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <string_view>

#include "avoidlab/estimators/bearing_jacobian.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/plant/uav.h"
#include "avoidlab/testing/central_differences.h"
#include "avoidlab/testing/conformance_flight.h"

namespace avoidlab::testing_support {

using Matrix23 = Eigen::Matrix<double, 2, 3>;

// Traits for an estimator whose native state is the object's inertial
// position (the Cartesian EKF and UKF, the smoother): the bearing of p - X
// and its Jacobian, a static state.
struct InertialPositionTraits {
  static Eigen::Vector2d Measure(const Eigen::Vector3d& p, const UavState& u) {
    return BearingOf<double>(Eigen::Vector3d(p - u.position));
  }
  static Matrix23 MeasurementJacobian(const Eigen::Vector3d& p,
                                      const UavState& u) {
    return BearingJacobian<double>(Eigen::Vector3d(p - u.position));
  }
  static double DynamicsJacobianError(const Eigen::Vector3d&,
                                      const Eigen::Vector3d&) {
    return 0.0;  // static object: the transition is the identity
  }
  static Eigen::Vector3d NativeFromSpherical(const Eigen::Vector3d& s,
                                             const UavState& u) {
    return u.position + SphericalToCartesian<double>(s);
  }
  static constexpr bool kLinearisedUpdate = true;
};

// The unscented prediction of the bearing from N(x, P), written here with
// the default weights (alpha 1, beta 2, kappa 0: n + lambda = 3, points at
// x and x +- sqrt(3) L_i with L L^T = P, mean weights 0 and 1/6,
// covariance weights 2 and 1/6), the azimuth averaged as the centre's plus
// the mean wrapped difference. S excludes R.
struct HandUnscentedBearing {
  Eigen::Vector2d z_hat;
  Eigen::Matrix2d S;
  Eigen::Matrix<double, 3, 2> P_xz;
};
template <class T>
HandUnscentedBearing UnscentedBearingByHand(const Eigen::Vector3d& x,
                                            const Eigen::Matrix3d& P,
                                            const UavState& uav) {
  const Eigen::Matrix3d L = P.llt().matrixL();
  std::array<Eigen::Vector3d, 7> chi;
  chi[0] = x;
  for (int i = 0; i < 3; ++i) {
    chi[1 + i] = x + std::sqrt(3.0) * L.col(i);
    chi[4 + i] = x - std::sqrt(3.0) * L.col(i);
  }
  std::array<Eigen::Vector2d, 7> z;
  for (int i = 0; i < 7; ++i) z[i] = T::Measure(chi[i], uav);
  auto residual = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return Eigen::Vector2d(WrapAngle(a(0) - b(0)), a(1) - b(1));
  };
  HandUnscentedBearing out;
  out.z_hat = z[0];
  for (int i = 1; i < 7; ++i) out.z_hat += residual(z[i], z[0]) / 6.0;
  out.z_hat(0) = WrapAngle(out.z_hat(0));
  out.S.setZero();
  out.P_xz.setZero();
  for (int i = 0; i < 7; ++i) {
    const double w = i == 0 ? 2.0 : 1.0 / 6.0;
    const Eigen::Vector2d dz = residual(z[i], out.z_hat);
    out.S += w * dz * dz.transpose();
    out.P_xz += w * (chi[i] - x) * dz.transpose();
  }
  return out;
}

// T::KalmanStepOptions() when the traits have it, else T::Options().
template <class T>
EstimatorOptions KalmanStepOptions() {
  if constexpr (requires { T::KalmanStepOptions(); }) {
    return T::KalmanStepOptions();
  } else {
    return T::Options();
  }
}

// T::kSampled, false when the traits do not say.
template <class T>
constexpr bool IsSampledEstimator() {
  if constexpr (requires { T::kSampled; }) {
    return T::kSampled;
  } else {
    return false;
  }
}

// T::kNoiseFreeConvergence, true when the traits do not say.
template <class T>
constexpr bool ChecksNoiseFreeConvergence() {
  if constexpr (requires { T::kNoiseFreeConvergence; }) {
    return T::kNoiseFreeConvergence;
  } else {
    return true;
  }
}

template <class T>
class EstimatorConformance : public ::testing::Test {};
TYPED_TEST_SUITE_P(EstimatorConformance);

TYPED_TEST_P(EstimatorConformance, IsInTheRegistry) {
  using T = TypeParam;
  const EstimatorRegistration* registration = FindEstimator(T::kName);
  ASSERT_NE(registration, nullptr)
      << T::kName
      << " is not registered; registered: " << RegisteredEstimatorList();
  const auto e = MakeEstimator(T::kName, T::Options());
  ASSERT_NE(e, nullptr);
  EXPECT_NE(dynamic_cast<typename T::Estimator*>(e.get()), nullptr);
  EXPECT_FALSE(registration->description.empty());
}

TYPED_TEST_P(EstimatorConformance,
             HandWrittenJacobiansMatchCentralDifferences) {
  using T = TypeParam;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> range(20.0, 800.0);
  std::uniform_real_distribution<double> azimuth(-2.5, 2.5);
  std::uniform_real_distribution<double> elevation(-1.2, 1.2);
  std::uniform_real_distribution<double> speed(-20.0, 20.0);
  UavState uav;
  uav.position = {10.0, -5.0, 3.0};
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d s(range(rng), azimuth(rng), elevation(rng));
    const Eigen::Vector3d x = T::NativeFromSpherical(s, uav);
    const Matrix23 H = T::MeasurementJacobian(x, uav);
    const Matrix23 numeric = CentralDifferenceJacobian(
        [&](const Eigen::Vector3d& p) { return T::Measure(p, uav); }, x,
        RelativeSteps(x, 1e-6, 1.0));
    EXPECT_LT((H - numeric).norm(), 1e-6 * std::max(1e-3, H.norm()))
        << "state " << x.transpose();
    const Eigen::Vector3d v_rel(speed(rng), speed(rng), speed(rng));
    EXPECT_LT(T::DynamicsJacobianError(s, v_rel), 1e-6);
  }
}

TYPED_TEST_P(EstimatorConformance,
             CovarianceSymmetricPositiveDefiniteEveryStep) {
  using T = TypeParam;
  WeavingFlight flight;
  for (int run = 0; run < T::kSpdRuns; ++run) {
    std::mt19937 rng(1000 + run);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> guess(0.5, 1.5);
    auto e = MakeEstimator(T::kName, T::Options());
    UavState uav = WeavingFlight::Start();
    Eigen::Vector3d rel = flight.obstacle - uav.position;
    auto noisy = [&](const Eigen::Vector3d& r) {
      const double sigma = BearingNoiseSigma(r.norm(), 20.0, 0.99,
                                             120.0 * std::numbers::pi / 180);
      return BearingFrom(r, sigma * Eigen::Vector2d(normal(rng), normal(rng)));
    };
    ASSERT_TRUE(e->Initialize(uav, noisy(rel), rel.norm() * guess(rng)).ok());
    for (int k = 0; k < 1000; ++k) {
      const Eigen::Vector3d a = WeavingFlight::Acceleration(k);
      const Status predicted = e->Predict({uav, a, WeavingFlight::kDt});
      ASSERT_TRUE(predicted.ok())
          << "run " << run << " step " << k << ": " << predicted.reason();
      uav = PropagateUav(uav, a, WeavingFlight::kDt);
      ASSERT_TRUE(SymmetricPositiveDefinite(e->Native().P)) << "run " << run;
      rel = flight.obstacle - uav.position;
      const Status s = e->Update(uav, noisy(rel));
      ASSERT_TRUE(s.ok()) << "run " << run << " step " << k << ": "
                          << s.reason();
      ASSERT_TRUE(SymmetricPositiveDefinite(e->Native().P))
          << "run " << run << " step " << k;
      ASSERT_TRUE(SymmetricPositiveDefinite(e->InertialCovariance(uav)));
    }
  }
}

// Noise-free bearings from a geometry with parallax: after the 20 s weave
// the estimate must sit within 1 % of the initial range (2.9 m) of the
// truth. With exact bearings the truth is the only fixed point, so what is
// left is the lag of each method; 1 % of range is far below the 25 %+ range
// errors that a method without parallax information keeps. The lag comes
// from the angle process noise: the paper's Q (0.025 rad^2/s) lets the
// bearing states random-walk at 0.16 rad/sqrt(s), so the filters discount
// parallax, by an amount that depends on the parametrisation (measured
// here: spherical 2.1 m, inverse depth 18 m of 290 m). This test is about
// using parallax, not about that tuning, so the EKFs' angle Q is 1/100 of
// the paper's (then 0.01 m and 0.10 m).
TYPED_TEST_P(EstimatorConformance, NoiseFreeBearingsWithParallaxConverge) {
  using T = TypeParam;
  if constexpr (!ChecksNoiseFreeConvergence<T>()) {
    GTEST_SKIP() << T::kName
                 << " reads noise-free bearings as evidence (its traits say "
                    "why)";
  }
  WeavingFlight flight;
  EstimatorOptions options = T::Options();
  options.q_azimuth /= 100.0;
  options.q_elevation /= 100.0;
  auto e = MakeEstimator(T::kName, options);
  UavState uav = WeavingFlight::Start();
  const double initial_range = (flight.obstacle - uav.position).norm();
  ASSERT_TRUE(e->Initialize(uav,
                            BearingFrom(flight.obstacle - uav.position,
                                        Eigen::Vector2d::Zero()),
                            1.4 * initial_range)
                  .ok());
  double error_at_10s = 0.0;
  for (int k = 0; k < WeavingFlight::kSteps; ++k) {
    const Eigen::Vector3d a = WeavingFlight::Acceleration(k);
    ASSERT_TRUE(e->Predict({uav, a, WeavingFlight::kDt}).ok());
    uav = PropagateUav(uav, a, WeavingFlight::kDt);
    ASSERT_TRUE(e->Update(uav, BearingFrom(flight.obstacle - uav.position,
                                           Eigen::Vector2d::Zero()))
                    .ok());
    if (k == 500) {
      error_at_10s = (e->InertialPosition(uav) - flight.obstacle).norm();
    }
  }
  const double error = (e->InertialPosition(uav) - flight.obstacle).norm();
  ::testing::Test::RecordProperty("final_error_m", std::to_string(error));
  EXPECT_LT(error, 0.01 * initial_range)
      << "error at 10 s " << error_at_10s << " m";
  EXPECT_LT(error, error_at_10s);
}

TYPED_TEST_P(EstimatorConformance, ReinitializationKeepsTheInertialPoint) {
  using T = TypeParam;
  auto e = MakeEstimator(T::kName, T::Options());
  UavState uav = WeavingFlight::Start();
  ASSERT_TRUE(e->Initialize(uav, {0.2, -0.1}, 350.0).ok());
  for (int k = 0; k < 50; ++k) {
    ASSERT_TRUE(e->Predict({uav, Eigen::Vector3d::Zero(), 0.02}).ok());
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.02);
    ASSERT_TRUE(e->Update(uav, {0.2 + 0.001 * k, -0.1}).ok());
  }
  const Eigen::Vector3d point(250.0, 80.0, -30.0);
  ASSERT_TRUE(e->Reinitialize(uav, point).ok());
  EXPECT_LT((e->InertialPosition(uav) - point).norm(), 1e-9 * point.norm());
  EXPECT_TRUE(SymmetricPositiveDefinite(e->InertialCovariance(uav)));
}

// The metrics seam: the truth mapped by NativeOf is the native state when the
// estimate is the truth, NativeError wraps angles, and every update reports
// an innovation whose S is symmetric positive definite.
TYPED_TEST_P(EstimatorConformance, NativeTruthMapAndInnovationReport) {
  using T = TypeParam;
  auto e = MakeEstimator(T::kName, KalmanStepOptions<T>());
  UavState uav = WeavingFlight::Start();
  ASSERT_FALSE(e->LastInnovation().valid);
  ASSERT_TRUE(e->Initialize(uav, {0.2, -0.1}, 350.0).ok());
  EXPECT_FALSE(e->LastInnovation().valid);
  // The estimate maps onto itself: NativeOf(InertialPosition) = Native().x.
  const Eigen::Vector3d estimate = e->InertialPosition(uav);
  EXPECT_LT(NativeError(*e, uav, estimate).norm(), 1e-9 * estimate.norm());
  // An object displaced from the estimate gives a non-zero native error.
  EXPECT_GT(NativeError(*e, uav, estimate + Eigen::Vector3d(5, 5, 5)).norm(),
            1e-6);
  // The declared state sizes the native estimate; the 6x6 covariance of
  // [position; velocity] holds the inertial one; a position state reports
  // no velocity; the estimate with its velocity maps onto itself.
  {
    const NativeEstimate n = e->Native();
    const int size = e->state() == EstimatedState::kPosition ? 3 : 6;
    EXPECT_EQ(n.x.size(), size);
    EXPECT_EQ(n.P.rows(), size);
    EXPECT_EQ(n.P.cols(), size);
    const Eigen::Matrix<double, 6, 6> S = e->InertialStateCovariance(uav);
    const Eigen::Matrix3d P = e->InertialCovariance(uav);
    const Eigen::Matrix3d S_position = S.topLeftCorner<3, 3>();
    EXPECT_LT((S_position - P).norm(), 1e-9 * P.norm());
    const Eigen::Vector3d velocity = e->InertialVelocity(uav);
    if (e->state() == EstimatedState::kPosition) {
      EXPECT_EQ(velocity, Eigen::Vector3d::Zero());
      const Eigen::Matrix3d S_velocity = S.bottomRightCorner<3, 3>();
      EXPECT_EQ(S_velocity, Eigen::Matrix3d::Zero());
    }
    EXPECT_LT(NativeError(*e, uav, estimate, velocity).norm(),
              1e-9 * estimate.norm());
  }
  const Bearing b{0.25, -0.08};
  ASSERT_TRUE(e->Predict({uav, Eigen::Vector3d::Zero(), 0.02}).ok());
  uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.02);
  const Eigen::Vector3d before = e->InertialPosition(uav);
  const NativeEstimate prior = e->Native();
  ASSERT_TRUE(e->Update(uav, b).ok());
  const Innovation& in = e->LastInnovation();
  ASSERT_TRUE(in.valid);
  // nu = bearing - predicted bearing from the state before the update: h at
  // the state for the linearised filters, the sigma points' mean bearing
  // for the Cartesian UKF.
  Eigen::Vector2d predicted = BearingOf<double>(before - uav.position);
  if constexpr (!T::kLinearisedUpdate) {
    predicted = UnscentedBearingByHand<T>(prior.x, prior.P, uav).z_hat;
  }
  EXPECT_NEAR(in.nu(0), WrapAngle(b.azimuth - predicted(0)), 1e-9);
  EXPECT_NEAR(in.nu(1), b.elevation - predicted(1), 1e-9);
  EXPECT_LT((in.S - in.S.transpose()).norm(), 1e-12 * in.S.norm());
  EXPECT_EQ(Eigen::LLT<Eigen::Matrix2d>(in.S).info(), Eigen::Success);
  // A non-finite bearing fails with the shared failure code.
  const Status bad = e->Update(uav, {std::nan(""), 0.0});
  EXPECT_EQ(bad.code(), FailureCode::kNonFinite) << bad.reason();
}

// One measurement update from a known prior against an update written
// here with R from the filter's own noise model at its prior range (eq
// 24-28). Linearised filters: the Kalman update K = P H^T (H P H^T + R)^-1,
// x+ = x + K nu, P+ = (I - K H) P with H the estimator's own Jacobian at the
// prior. The Cartesian UKF: the unscented update K = P_xz S^-1, x+ = x +
// K (z - z_hat), P+ = P - K S K^T from the sigma points written above.
TYPED_TEST_P(EstimatorConformance, SingleUpdateMatchesAHandWrittenOne) {
  using T = TypeParam;
  if constexpr (IsSampledEstimator<T>()) {
    GTEST_SKIP() << T::kName
                 << " is a sampled estimator: its update reweights "
                    "particles, no Kalman step to compare with";
  }
  const EstimatorOptions options = KalmanStepOptions<T>();
  auto e = MakeEstimator(T::kName, options);
  UavState uav = WeavingFlight::Start();
  ASSERT_TRUE(e->Initialize(uav, {0.3, 0.05}, 320.0).ok());
  // A prior with correlations: lateral motion and one zero-innovation
  // update (for the smoother: its first solve, after which its reported P
  // is the inverse of its information at the estimate).
  const Eigen::Vector3d a(0, 3, -1);
  ASSERT_TRUE(e->Predict({uav, a, 0.5}).ok());
  uav = PropagateUav(uav, a, 0.5);
  {
    const Eigen::Vector2d h = T::Measure(e->Native().x, uav);
    ASSERT_TRUE(e->Update(uav, {h(0), h(1)}).ok());
  }
  ASSERT_TRUE(e->Predict({uav, a, 0.5}).ok());
  uav = PropagateUav(uav, a, 0.5);
  const NativeEstimate prior = e->Native();
  const Eigen::Vector3d prior_inertial = e->InertialPosition(uav);
  const double range = (prior_inertial - uav.position).norm();
  const double sigma = BearingNoiseSigma(range, options.m0, options.delta,
                                         options.width_of_view_rad());
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sigma * sigma;
  const Matrix23 H = T::MeasurementJacobian(prior.x, uav);
  const Eigen::Vector2d nu = T::kExactKalmanStep ? Eigen::Vector2d(0.01, -0.006)
                                                 : Eigen::Vector2d::Zero();
  const Eigen::Vector2d predicted = T::Measure(prior.x, uav);
  const Bearing z{predicted(0) + nu(0), predicted(1) + nu(1)};
  ASSERT_TRUE(e->Update(uav, z).ok());

  Eigen::Vector3d x_expected;
  Eigen::Matrix3d P_expected;
  if constexpr (T::kLinearisedUpdate) {
    const Eigen::Matrix2d S = H * prior.P * H.transpose() + R;
    const Eigen::Matrix<double, 3, 2> K = prior.P * H.transpose() * S.inverse();
    x_expected = prior.x + K * nu;
    P_expected = (Eigen::Matrix3d::Identity() - K * H) * prior.P;
  } else {
    const HandUnscentedBearing u =
        UnscentedBearingByHand<T>(prior.x, prior.P, uav);
    const Eigen::Matrix2d S = u.S + R;
    const Eigen::Matrix<double, 3, 2> K = u.P_xz * S.inverse();
    const Eigen::Vector2d innovation(WrapAngle(z.azimuth - u.z_hat(0)),
                                     z.elevation - u.z_hat(1));
    x_expected = prior.x + K * innovation;
    P_expected = prior.P - K * S * K.transpose();
  }
  const NativeEstimate posterior = e->Native();
  EXPECT_LT((posterior.x - x_expected).norm(), 1e-10 * x_expected.norm())
      << posterior.x.transpose() << " vs " << x_expected.transpose();
  EXPECT_LT((posterior.P - P_expected).norm(), 1e-10 * P_expected.norm())
      << "\n"
      << posterior.P << "\nvs\n"
      << P_expected;
}

// Names the instances after the registered names (T::kName).
struct ConformanceName {
  template <class T>
  static std::string GetName(int) {
    return std::string(T::kName);
  }
};

REGISTER_TYPED_TEST_SUITE_P(EstimatorConformance, IsInTheRegistry,
                            HandWrittenJacobiansMatchCentralDifferences,
                            CovarianceSymmetricPositiveDefiniteEveryStep,
                            NoiseFreeBearingsWithParallaxConverge,
                            ReinitializationKeepsTheInertialPoint,
                            NativeTruthMapAndInnovationReport,
                            SingleUpdateMatchesAHandWrittenOne);

}  // namespace avoidlab::testing_support

// Runs the suite on the estimators described by the traits structs
// `...`; `Prefix` names the instantiation (test names read
// Prefix/EstimatorConformance/<kName>.<check>). Use it outside any
// namespace, naming the traits with their namespace.
#define AVOIDLAB_ESTIMATOR_CONFORMANCE(Prefix, ...)                          \
  namespace avoidlab::testing_support {                                      \
  using Prefix##ConformanceTypes = ::testing::Types<__VA_ARGS__>;            \
  INSTANTIATE_TYPED_TEST_SUITE_P(Prefix, EstimatorConformance,               \
                                 Prefix##ConformanceTypes, ConformanceName); \
  }                                                                          \
  static_assert(true, "a semicolon after the macro")
