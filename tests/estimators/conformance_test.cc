// One typed suite over every estimator (docs/design.md, Testing habits):
// hand-written Jacobians against central differences, covariance symmetric
// positive definite after every step, convergence with noise-free bearings
// and parallax, re-initialisation at an inertial point, and a linearised
// single step against a hand-written Kalman update.

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <array>
#include <random>

#include "estimators/batch_smoother.h"
#include "estimators/bearing_jacobian.h"
#include "estimators/cartesian_ekf.h"
#include "estimators/inverse_depth_model.h"
#include "estimators/registry.h"
#include "estimators/relative_ekf.h"
#include "estimators/spherical_model.h"
#include "estimators/unscented_kf.h"
#include "plant/bearing.h"
#include "plant/spherical.h"
#include "tests/support/central_differences.h"

namespace avoidlab {
namespace {

using Matrix23 = Eigen::Matrix<double, 2, 3>;

// Per-estimator facts the suite needs: its native measurement function
// h(x) and the hand-written Jacobian the estimator itself uses.
template <class E>
struct Traits;

template <>
struct Traits<SphericalEkf> {
  static constexpr EstimatorKind kKind = EstimatorKind::kSphericalEkf;
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static Eigen::Vector2d Measure(const Eigen::Vector3d& x, const UavState&) {
    return x.tail<2>();  // eq 5
  }
  static Matrix23 MeasurementJacobian(const Eigen::Vector3d&, const UavState&) {
    Matrix23 C;
    C << 0, 1, 0, 0, 0, 1;  // eq 5, C constant
    return C;
  }
  // Hand-written dynamics Jacobian (docs/NOTES.md §5) against central
  // differences.
  static double DynamicsJacobianError(const Eigen::Vector3d& x,
                                      const Eigen::Vector3d& v_rel) {
    const Eigen::Matrix3d A = SphericalDynamicsJacobian(x, v_rel);
    const Eigen::Matrix3d numeric = testing_support::CentralDifferenceJacobian(
        [&](const Eigen::Vector3d& p) {
          return SphericalDynamics<double>(p, v_rel);
        },
        x, testing_support::RelativeSteps(x, 1e-6, 1.0));
    return (A - numeric).norm() / std::max(1e-12, A.norm());
  }
  static Eigen::Vector3d NativeFromSpherical(const Eigen::Vector3d& s,
                                             const UavState&) {
    return s;
  }
  static constexpr bool kExactKalmanStep = true;
  static constexpr bool kLinearisedUpdate = true;
  static constexpr int kSpdRuns = 20;
};

// The iterated EKF is the spherical filter with a different update: its
// iterate re-evaluates R_k at the posterior range, so a single hand-written
// Kalman step matches it only with zero innovation (iterated_ekf_test.cc
// checks its fixed point with a non-zero one).
template <>
struct Traits<IteratedEkf> : Traits<SphericalEkf> {
  static constexpr EstimatorKind kKind = EstimatorKind::kIteratedEkf;
  static constexpr bool kExactKalmanStep = false;
};

template <>
struct Traits<InverseDepthEkf> {
  static constexpr EstimatorKind kKind = EstimatorKind::kInverseDepthEkf;
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static Eigen::Vector2d Measure(const Eigen::Vector3d& x, const UavState&) {
    return x.head<2>();  // (theta, phi) of (theta, phi, rho)
  }
  static Matrix23 MeasurementJacobian(const Eigen::Vector3d&, const UavState&) {
    Matrix23 C;
    C << 1, 0, 0, 0, 1, 0;
    return C;
  }
  // InverseDepthDynamicsJacobian against central differences at the
  // inverse-depth state of s.
  static double DynamicsJacobianError(const Eigen::Vector3d& s,
                                      const Eigen::Vector3d& v_rel) {
    const Eigen::Vector3d x = SphericalToInverseDepth(s);
    const Eigen::Matrix3d A = InverseDepthDynamicsJacobian(x, v_rel);
    const Eigen::Matrix3d numeric = testing_support::CentralDifferenceJacobian(
        [&](const Eigen::Vector3d& p) {
          return InverseDepthDynamics<double>(p, v_rel);
        },
        x, testing_support::RelativeSteps(x, 1e-6, 1e-3));
    return (A - numeric).norm() / std::max(1e-12, A.norm());
  }
  static Eigen::Vector3d NativeFromSpherical(const Eigen::Vector3d& s,
                                             const UavState&) {
    return SphericalToInverseDepth(s);
  }
  static constexpr bool kExactKalmanStep = true;
  static constexpr bool kLinearisedUpdate = true;
  static constexpr int kSpdRuns = 20;
};

// The spherical and inverse-depth UKFs measure linearly (C picks the
// angles), so their unscented update is the Kalman update to rounding; the
// models and Jacobians are the EKFs' (the UKFs use only the models).
template <>
struct Traits<SphericalUkf> : Traits<SphericalEkf> {
  static constexpr EstimatorKind kKind = EstimatorKind::kSphericalUkf;
};
template <>
struct Traits<InverseDepthUkf> : Traits<InverseDepthEkf> {
  static constexpr EstimatorKind kKind = EstimatorKind::kInverseDepthUkf;
};

// The two Cartesian-position estimators share the bearing model of p - X.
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

template <>
struct Traits<CartesianEkf> : InertialPositionTraits {
  static constexpr EstimatorKind kKind = EstimatorKind::kCartesianEkf;
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static constexpr bool kExactKalmanStep = true;
  static constexpr int kSpdRuns = 20;
};

template <>
struct Traits<BatchSmoother> : InertialPositionTraits {
  static constexpr EstimatorKind kKind = EstimatorKind::kBatchSmoother;
  static EstimatorOptions Options() {
    EstimatorOptions o;
    o.smoother.cadence = 1;  // solve at every update, like a filter
    return o;
  }
  // A batch solve is not a Kalman step; with zero innovation its MAP stays
  // at the prior and its covariance must equal the Kalman posterior
  // (P0^-1 + H^T R^-1 H)^-1 exactly (information form).
  static constexpr bool kExactKalmanStep = false;
  static constexpr int kSpdRuns = 5;  // a solve per step: fewer runs
};

// The Cartesian UKF sends the sigma points through the nonlinear bearing:
// its predicted bearing is their weighted mean, not h at the mean, and its
// update is the unscented one, checked against one written here
// (ukf_test.cc checks that it tends to the EKF's as P shrinks).
template <>
struct Traits<CartesianUkf> : InertialPositionTraits {
  static constexpr EstimatorKind kKind = EstimatorKind::kCartesianUkf;
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static constexpr bool kExactKalmanStep = true;  // exact unscented step
  static constexpr bool kLinearisedUpdate = false;
  static constexpr int kSpdRuns = 20;
};

// The flight used throughout: 10 s straight at 15 m/s, then 20 s weaving
// (parallax), dt = 0.02 s; obstacle about 290 m away, 32 deg off the track.
struct WeavingFlight {
  static constexpr double kDt = 0.02;
  static constexpr int kSteps = 1500;
  Eigen::Vector3d obstacle{240.0, 150.0, -60.0};

  static Eigen::Vector3d Acceleration(int k) {
    const double t = k * kDt;
    if (t < 10.0) return Eigen::Vector3d::Zero();
    return {0.0, 4.0 * std::sin(0.6 * (t - 10.0)),
            -2.0 * std::sin(0.4 * (t - 10.0))};
  }
  static UavState Start() {
    UavState u;
    u.velocity = {15.0, 0.0, 0.0};
    return u;
  }
};

Bearing BearingFrom(const Eigen::Vector3d& relative,
                    const Eigen::Vector2d& noise) {
  const Eigen::Vector2d b = BearingOf<double>(relative);
  return {WrapAngle(b(0) + noise(0)), b(1) + noise(1)};
}

bool SymmetricPositiveDefinite(const Eigen::Matrix3d& P) {
  return P.allFinite() && (P - P.transpose()).norm() <= 1e-9 * P.norm() &&
         Eigen::LLT<Eigen::Matrix3d>(P).info() == Eigen::Success;
}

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

template <class E>
class EstimatorConformance : public ::testing::Test {};

using AllEstimators =
    ::testing::Types<SphericalEkf, CartesianEkf, BatchSmoother, InverseDepthEkf,
                     IteratedEkf, SphericalUkf, InverseDepthUkf, CartesianUkf>;
class EstimatorNames {
 public:
  template <class E>
  static std::string GetName(int) {
    return std::string(kEstimatorNames[static_cast<int>(Traits<E>::kKind)]);
  }
};
TYPED_TEST_SUITE(EstimatorConformance, AllEstimators, EstimatorNames);

TYPED_TEST(EstimatorConformance, IsInTheRegistry) {
  using T = Traits<TypeParam>;
  const auto e = MakeEstimator(T::kKind, T::Options());
  ASSERT_NE(e, nullptr);
  EXPECT_NE(dynamic_cast<TypeParam*>(e.get()), nullptr);
  bool listed = false;
  for (const EstimatorInfo& info : RegisteredEstimators()) {
    listed = listed || info.kind == T::kKind;
  }
  EXPECT_TRUE(listed);
}

TYPED_TEST(EstimatorConformance, HandWrittenJacobiansMatchCentralDifferences) {
  using T = Traits<TypeParam>;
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
    const Matrix23 numeric = testing_support::CentralDifferenceJacobian(
        [&](const Eigen::Vector3d& p) { return T::Measure(p, uav); }, x,
        testing_support::RelativeSteps(x, 1e-6, 1.0));
    EXPECT_LT((H - numeric).norm(), 1e-6 * std::max(1e-3, H.norm()))
        << "state " << x.transpose();
    const Eigen::Vector3d v_rel(speed(rng), speed(rng), speed(rng));
    EXPECT_LT(T::DynamicsJacobianError(s, v_rel), 1e-6);
  }
}

TYPED_TEST(EstimatorConformance, CovarianceSymmetricPositiveDefiniteEveryStep) {
  using T = Traits<TypeParam>;
  WeavingFlight flight;
  for (int run = 0; run < T::kSpdRuns; ++run) {
    std::mt19937 rng(1000 + run);
    std::normal_distribution<double> normal;
    std::uniform_real_distribution<double> guess(0.5, 1.5);
    auto e = MakeEstimator(T::kKind, T::Options());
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
TYPED_TEST(EstimatorConformance, NoiseFreeBearingsWithParallaxConverge) {
  using T = Traits<TypeParam>;
  WeavingFlight flight;
  EstimatorOptions options = T::Options();
  options.q_azimuth /= 100.0;
  options.q_elevation /= 100.0;
  auto e = MakeEstimator(T::kKind, options);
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

TYPED_TEST(EstimatorConformance, ReinitializationKeepsTheInertialPoint) {
  using T = Traits<TypeParam>;
  auto e = MakeEstimator(T::kKind, T::Options());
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
TYPED_TEST(EstimatorConformance, NativeTruthMapAndInnovationReport) {
  using T = Traits<TypeParam>;
  auto e = MakeEstimator(T::kKind, T::Options());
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
TYPED_TEST(EstimatorConformance, SingleUpdateMatchesAHandWrittenOne) {
  using T = Traits<TypeParam>;
  const EstimatorOptions options = T::Options();
  auto e = MakeEstimator(T::kKind, options);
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

}  // namespace
}  // namespace avoidlab
