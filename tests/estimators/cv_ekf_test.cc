// The constant-velocity EKF and the models apart from filters it is built
// from (motion_model.h, bearing_model.h): the moving-state conformance --
// its declared state, the bearing model's Jacobian against central
// differences, the motion model exactly F x and F P F^T + Q, one step
// against a hand-written Kalman filter, the covariance positive definite
// every step under noise, and convergence on a moving object once the
// ownship manoeuvres.

#include "avoidlab/estimators/cv_ekf.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <random>

#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/testing/central_differences.h"

namespace avoidlab {
namespace {

using Vector6 = CvEkf::Vector6;
using Matrix6 = CvEkf::Matrix6;
constexpr double kDegree = std::numbers::pi / 180.0;

Bearing TrueBearingOf(const Eigen::Vector3d& relative) {
  const Eigen::Vector2d b = BearingOf<double>(relative);
  return {b(0), b(1)};
}

MovingObjectOptions Constant(double sigma_deg) {
  MovingObjectOptions o;
  o.noise_model = BearingNoiseModel::kConstant;
  o.sigma_deg = sigma_deg;
  return o;
}

TEST(CvEkf, DeclaresAMovingState) {
  const CvEkf e(EstimatorBeliefs{}, MovingObjectOptions{});
  EXPECT_EQ(e.state(), EstimatedState::kPositionVelocity);
  const RangeParameterisedCvEkf bank(EstimatorBeliefs{}, {}, MovingObjectOptions{});
  EXPECT_EQ(bank.state(), EstimatedState::kPositionVelocity);
  int found = 0;
  for (const EstimatorRegistration& r : RegisteredEstimators()) {
    if (r.name != "cv_ekf" && r.name != "rp_cv_ekf") continue;
    ++found;
    EXPECT_EQ(r.state, EstimatedState::kPositionVelocity) << r.name;
    EXPECT_EQ(r.native_components.size(), 6u) << r.name;
  }
  EXPECT_EQ(found, 2);
}

TEST(BearingModel, JacobianMatchesCentralDifferences) {
  const BearingModel model(BearingNoiseModel::kConstant, 20, 0.99, 2.0, 0.01);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-500.0, 500.0);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d d(u(rng), u(rng), 0.3 * u(rng));
    if (d.head<2>().norm() < 10.0) continue;
    const Eigen::Matrix<double, 2, 3> numeric =
        testing_support::CentralDifferenceJacobian(
            [&](const Eigen::Vector3d& p) { return model.Predict(p); }, d,
            testing_support::RelativeSteps(d, 1e-6, 1.0),
            [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
              return Eigen::Vector2d(WrapAngle(a(0) - b(0)), a(1) - b(1));
            });
    const Eigen::Matrix<double, 2, 3> H = model.Jacobian(d);
    EXPECT_LT((H - numeric).norm(), 1e-6 * H.norm()) << d.transpose();
  }
  // Its noise: constant, or eq 16-17 at the range.
  EXPECT_DOUBLE_EQ(model.Covariance(5.0)(0, 0), 1e-4);
  const BearingModel eq16(BearingNoiseModel::kRangeDependent, 20, 0.99, 2.0,
                          0.01);
  const double sigma = BearingNoiseSigma(300.0, 20, 0.99, 2.0);
  EXPECT_DOUBLE_EQ(eq16.Covariance(300.0)(1, 1), sigma * sigma);
}

TEST(MotionModel, PredictionIsTheLinearModel) {
  const ObjectMotionModel ncv{ObjectMotion::kNearlyConstantVelocity, 0.3};
  const MotionModel model(ncv);
  Vector6 x;
  x << 1, 2, 3, 4, 5, 6;
  Matrix6 P = Matrix6::Identity() * 2.0;
  P(0, 4) = P(4, 0) = 0.5;
  const Vector6 x0 = x;
  const Matrix6 P0 = P;
  model.Predict(1.5, x, P);
  const Matrix6 F = ncv.Transition(1.5);
  EXPECT_LT((x - F * x0).norm(), 1e-12);
  EXPECT_LT((P - (F * P0 * F.transpose() + ncv.Noise(1.5))).norm(), 1e-12);
}

// One predict and one update against the textbook EKF written out here:
// x- = F x, P- = F P F^T + Q; H = [dh/dp 0]; S = H P- H^T + R;
// K = P- H^T S^-1; x+ = x- + K nu; P+ = (I - K H) P- (I - K H)^T + K R K^T.
TEST(CvEkf, OneStepIsTheHandWrittenKalmanFilter) {
  MovingObjectOptions o = Constant(0.5);
  o.speed_guess = 3.0;
  CvEkf e(EstimatorBeliefs{}, o);
  UavState uav;
  uav.velocity = {12.0, 1.0, -0.5};
  ASSERT_TRUE(e.Initialize(uav, {0.3, 0.05}, 400.0).ok());
  const NativeEstimate start = e.Native();
  ASSERT_EQ(start.x.size(), 6);
  const Vector6 x0 = start.x;
  const Matrix6 P0 = start.P;
  // The prior: the range guess along the first bearing, heading for the
  // UAV at the speed guess.
  const Eigen::Vector3d relative =
      SphericalToCartesian<double>(Eigen::Vector3d(400.0, 0.3, 0.05));
  EXPECT_LT((x0.head<3>() - relative).norm(), 1e-9);
  EXPECT_LT((x0.tail<3>() + 3.0 * relative.normalized()).norm(), 1e-12);

  const double dt = 0.1;
  ASSERT_TRUE(e.Predict({uav, Eigen::Vector3d::Zero(), dt}).ok());
  uav = PropagateUav(uav, Eigen::Vector3d::Zero(), dt);
  const Bearing z{0.31, 0.045};
  ASSERT_TRUE(e.Update(uav, z).ok());

  const ObjectMotionModel belief{ObjectMotion::kNearlyConstantVelocity, o.q};
  const Matrix6 F = belief.Transition(dt);
  const Vector6 xp = F * x0;
  const Matrix6 Pp = F * P0 * F.transpose() + belief.Noise(dt);
  const Eigen::Vector3d d = xp.head<3>() - uav.position;
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  const double rho2 = d.x() * d.x() + d.y() * d.y(), rho = std::sqrt(rho2);
  const double r2 = rho2 + d.z() * d.z();
  H(0, 0) = -d.y() / rho2;
  H(0, 1) = d.x() / rho2;
  H(1, 0) = -d.x() * d.z() / (rho * r2);
  H(1, 1) = -d.y() * d.z() / (rho * r2);
  H(1, 2) = rho / r2;
  const double sigma = 0.5 * kDegree;
  const Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * sigma * sigma;
  const Eigen::Vector2d nu(z.azimuth - std::atan2(d.y(), d.x()),
                           z.elevation - std::atan2(d.z(), rho));
  const Eigen::Matrix2d S = H * Pp * H.transpose() + R;
  const Eigen::Matrix<double, 6, 2> K = Pp * H.transpose() * S.inverse();
  const Vector6 x1 = xp + K * nu;
  const Matrix6 I_KH = Matrix6::Identity() - K * H;
  const Matrix6 P1 = I_KH * Pp * I_KH.transpose() + K * R * K.transpose();

  const NativeEstimate after = e.Native();
  EXPECT_LT((after.x - x1).norm(), 1e-9 * x1.norm());
  EXPECT_LT((after.P - P1).norm(), 1e-9 * P1.norm());
  EXPECT_LT((e.LastInnovation().nu - nu).norm(), 1e-12);
  EXPECT_TRUE(e.LastInnovation().applied);
  // The native state is the inertial one, and maps onto itself.
  EXPECT_LT(
      NativeError(e, uav, e.InertialPosition(uav), e.InertialVelocity(uav))
          .norm(),
      1e-12);
}

// A moving object seen from an ownship that flies straight, then turns:
// before the turn the range is unobservable; after it, noise-free bearings
// bring position and velocity to the truth. Every step of a noisy flight
// keeps the covariance positive definite.
class CvEkfFlight {
 public:
  explicit CvEkfFlight(double noise_rad, unsigned seed)
      : noise_(noise_rad), rng_(seed) {}
  // Flies 120 s at 0.1 s steps; returns the final errors.
  void Fly(Estimator& e, double& position_error, double& velocity_error) {
    UavState uav;
    uav.velocity = {15.0, 0.0, 0.0};
    Eigen::Vector3d p(600.0, 250.0, 20.0);
    const Eigen::Vector3d v(-4.0, -3.0, 0.0);
    std::normal_distribution<double> n(0.0, 1.0);
    auto measure = [&](const Eigen::Vector3d& rel) {
      Bearing b = TrueBearingOf(rel);
      b.azimuth = WrapAngle(b.azimuth + noise_ * n(rng_));
      b.elevation += noise_ * n(rng_);
      return b;
    };
    ASSERT_TRUE(e.Initialize(uav, measure(p - uav.position),
                             0.7 * (p - uav.position).norm())
                    .ok());
    const double dt = 0.1;
    for (int k = 1; k <= 1200; ++k) {
      // A turn of 0.4 rad/s from 30 s to 36 s, level.
      Eigen::Vector3d a = Eigen::Vector3d::Zero();
      if (k > 300 && k <= 360) {
        a = 0.4 * Eigen::Vector3d(-uav.velocity.y(), uav.velocity.x(), 0.0);
      }
      ASSERT_TRUE(e.Predict({uav, a, dt}).ok()) << k;
      uav = PropagateUav(uav, a, dt);
      p += v * dt;
      ASSERT_TRUE(e.Update(uav, measure(p - uav.position)).ok()) << k;
      const Eigen::Matrix<double, 6, 6> P = e.InertialStateCovariance(uav);
      const bool positive_definite =
          Eigen::LLT<Eigen::Matrix<double, 6, 6>>(P).info() == Eigen::Success;
      ASSERT_TRUE(P.allFinite() && positive_definite) << k;
      ASSERT_LT((P - P.transpose()).norm(), 1e-9 * P.norm()) << k;
    }
    position_error = (e.InertialPosition(uav) - p).norm();
    velocity_error = (e.InertialVelocity(uav) - v).norm();
  }

 private:
  double noise_;
  std::mt19937 rng_;
};

TEST(CvEkf, ConvergesOnAMovingObjectAfterTheOwnshipTurns) {
  MovingObjectOptions o = Constant(0.01);
  o.motion = MovingBelief::kConstantVelocity;
  CvEkf e(EstimatorBeliefs{}, o);
  double position_error = 0.0, velocity_error = 0.0;
  CvEkfFlight(0.0, 1).Fly(e, position_error, velocity_error);
  EXPECT_LT(position_error, 1.0);
  EXPECT_LT(velocity_error, 0.05);
}

TEST(CvEkf, CovarianceStaysPositiveDefiniteUnderNoise) {
  for (unsigned seed = 0; seed < 10; ++seed) {
    CvEkf e(EstimatorBeliefs{}, Constant(0.5));
    double position_error = 0.0, velocity_error = 0.0;
    CvEkfFlight(0.5 * kDegree, seed).Fly(e, position_error, velocity_error);
    EXPECT_TRUE(std::isfinite(position_error)) << seed;
  }
}

// The bank over one component is that component: every step of a bank of
// one CvEkf equals a CvEkf with the component's beliefs, to the bit.
TEST(RpCvEkf, OneComponentIsTheComponentFilter) {
  RangeParameterisedEkfOptions one;
  one.components = 1;
  const MovingObjectOptions o = Constant(0.5);
  RangeParameterisedCvEkf bank(EstimatorBeliefs{}, one, o);
  CvEkf ekf(RangeParameterisedCvEkf::ComponentBeliefs(EstimatorBeliefs{}, one),
            RangeParameterisedCvEkf::ComponentOptions(o));
  UavState uav;
  uav.velocity = {15.0, 0.0, 0.0};
  const Eigen::Vector3d p(600.0, 250.0, 20.0), v(-4.0, -3.0, 0.0);
  ASSERT_TRUE(bank.Initialize(uav, TrueBearingOf(p), 500.0).ok());
  ASSERT_TRUE(ekf.Initialize(uav, TrueBearingOf(p), 500.0).ok());
  Eigen::Vector3d object = p;
  for (int k = 1; k <= 50; ++k) {
    ASSERT_TRUE(bank.Predict({uav, Eigen::Vector3d::Zero(), 0.1}).ok());
    ASSERT_TRUE(ekf.Predict({uav, Eigen::Vector3d::Zero(), 0.1}).ok());
    uav = PropagateUav(uav, Eigen::Vector3d::Zero(), 0.1);
    object += v * 0.1;
    const Bearing b = TrueBearingOf(object - uav.position);
    ASSERT_TRUE(bank.Update(uav, b).ok());
    ASSERT_TRUE(ekf.Update(uav, b).ok());
    EXPECT_EQ(bank.Native().x, ekf.Native().x) << k;
    EXPECT_EQ(bank.InertialVelocity(uav), ekf.InertialVelocity(uav)) << k;
  }
}

TEST(RpCvEkf, ConvergesOnAMovingObjectAfterTheOwnshipTurns) {
  MovingObjectOptions o = Constant(0.01);
  o.motion = MovingBelief::kConstantVelocity;
  RangeParameterisedCvEkf bank(EstimatorBeliefs{}, {}, o);
  double position_error = 0.0, velocity_error = 0.0;
  CvEkfFlight(0.0, 1).Fly(bank, position_error, velocity_error);
  EXPECT_LT(position_error, 1.0);
  EXPECT_LT(velocity_error, 0.05);
  EXPECT_GE(bank.live_components(), 1);
}

TEST(RpCvEkf, CovarianceStaysPositiveDefiniteUnderNoise) {
  for (unsigned seed = 0; seed < 5; ++seed) {
    RangeParameterisedCvEkf bank(EstimatorBeliefs{}, {}, Constant(0.5));
    double position_error = 0.0, velocity_error = 0.0;
    CvEkfFlight(0.5 * kDegree, seed).Fly(bank, position_error, velocity_error);
    EXPECT_TRUE(std::isfinite(position_error)) << seed;
  }
}

}  // namespace
}  // namespace avoidlab
