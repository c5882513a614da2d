#include "avoidlab/estimators/msc_ekf.h"

#include <ceres/jet.h>

#include <Eigen/Cholesky>
#include <array>
#include <cmath>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/moving_object_prior.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {
namespace {

constexpr std::string_view kMsc = "msc_ekf";
// y's angle components: theta (3) and phi (4).
constexpr std::array<bool, 6> kMscAngles = {false, false, false,
                                            true,  false, false};
using MscJet = ceres::Jet<double, 6>;
template <class T>
using MscVector = Eigen::Matrix<T, 6, 1>;

// y of q = (d, d_dot), the relative position and velocity.
template <class T>
MscVector<T> MscOfRelative(const MscVector<T>& q) {
  using std::atan2;
  using std::sqrt;
  const T dx = q(0), dy = q(1), dz = q(2);
  const T vx = q(3), vy = q(4), vz = q(5);
  const T rho2 = dx * dx + dy * dy;
  const T rho = sqrt(rho2);
  const T r2 = rho2 + dz * dz;
  MscVector<T> y;
  y(0) = (dx * vy - dy * vx) / rho2;                           // theta_dot
  y(1) = (vz * rho2 - dz * (dx * vx + dy * vy)) / (r2 * rho);  // phi_dot
  y(2) = (dx * vx + dy * vy + dz * vz) / r2;                   // r_dot / r
  y(3) = atan2(dy, dx);                                        // theta
  y(4) = atan2(dz, rho);                                       // phi
  y(5) = T(1.0) / sqrt(r2);                                    // 1 / r
  return y;
}

// q = (d, d_dot) of y: d = r u(theta, phi), d_dot = r ((r_dot / r) u +
// theta_dot du/dtheta + phi_dot du/dphi).
template <class T>
MscVector<T> RelativeOfMsc(const MscVector<T>& y) {
  using std::cos;
  using std::sin;
  const T r = T(1.0) / y(5);
  const T ct = cos(y(3)), st = sin(y(3)), cp = cos(y(4)), sp = sin(y(4));
  const Eigen::Matrix<T, 3, 1> u(cp * ct, cp * st, sp);
  const Eigen::Matrix<T, 3, 1> u_theta(-cp * st, cp * ct, T(0.0));
  const Eigen::Matrix<T, 3, 1> u_phi(-sp * ct, -sp * st, cp);
  MscVector<T> q;
  q.template head<3>() = r * u;
  q.template tail<3>() = r * (y(2) * u + y(0) * u_theta + y(1) * u_phi);
  return q;
}

// The value and Jacobian of f at x, by forward-mode differentiation.
template <class F>
Eigen::Matrix<double, 6, 6> MscJacobianOf(const F& f,
                                          const MscVector<double>& x,
                                          MscVector<double>* value = nullptr) {
  MscVector<MscJet> xj;
  for (int i = 0; i < 6; ++i) xj(i) = MscJet(x(i), i);
  const MscVector<MscJet> fj = f(xj);
  Eigen::Matrix<double, 6, 6> J;
  for (int i = 0; i < 6; ++i) {
    J.row(i) = fj(i).v.transpose();
    if (value) (*value)(i) = fj(i).a;
  }
  return J;
}

}  // namespace

MscEkf::MscEkf(const EstimatorBeliefs& shared, const MovingObjectOptions& o)
    : shared_(shared),
      options_(o),
      motion_(MotionBelief(o)),
      bearing_(MakeBearingModel(shared, o)) {}

MscEkf::Vector6 MscEkf::FromRelative(const Vector6& relative) {
  return MscOfRelative<double>(relative);
}
MscEkf::Vector6 MscEkf::ToRelative(const Vector6& y) {
  return RelativeOfMsc<double>(y);
}
MscEkf::Matrix6 MscEkf::ToRelativeJacobian(const Vector6& y) {
  return MscJacobianOf([](const auto& v) { return RelativeOfMsc(v); }, y);
}

Status MscEkf::Start(const UavState& uav, const Eigen::Vector3d& relative,
                     const Eigen::Vector3d& velocity) {
  if (!(relative.head<2>().norm() > 0.0)) {
    return Status::Error(FailureCode::kInvalidState,
                         "msc_ekf: line of sight vertical, azimuth undefined");
  }
  // The prior of [p; v] (moving_object_prior.h), relative to the UAV,
  // mapped into y to first order.
  Vector6 q;
  q << relative, velocity - uav.velocity;
  const Matrix6 Pq =
      PriorStateCovariance(shared_, options_, uav, relative, e_r_);
  Vector6 y;
  const Matrix6 J =
      MscJacobianOf([](const auto& v) { return MscOfRelative(v); }, q, &y);
  Matrix6 P = J * Pq * J.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(kMsc, "initial covariance");
  }
  y_ = y;
  P_ = P;
  reference_ = uav;
  return Status::Ok();
}

void MscEkf::Rereference(const UavState& uav) {
  const Eigen::Vector3d dp = reference_.position - uav.position;
  const Eigen::Vector3d dv = reference_.velocity - uav.velocity;
  reference_ = uav;
  if (dp.isZero(0.0) && dv.isZero(0.0)) return;
  auto shift = [&](const auto& y) {
    using T = typename std::decay_t<decltype(y)>::Scalar;
    MscVector<T> q = RelativeOfMsc(y);
    for (int i = 0; i < 3; ++i) {
      q(i) += T(dp(i));
      q(3 + i) += T(dv(i));
    }
    return MscOfRelative(q);
  };
  Vector6 y;
  const Matrix6 J = MscJacobianOf(shift, y_, &y);
  P_ = J * P_ * J.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  y(3) = WrapAngle(y(3));
  y_ = y;
}

Status MscEkf::Initialize(const UavState& uav, const Bearing& first,
                          double range_guess) {
  if (Status s = CheckFiniteBearing(kMsc, first, "first bearing"); !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite() || !uav.velocity.allFinite()) {
    return NonFinite(kMsc, "UAV state");
  }
  if (Status s = CheckRangeGuess(kMsc, range_guess, shared_.min_range);
      !s.ok()) {
    return s;
  }
  const Eigen::Vector3d relative = SphericalToCartesian<double>(
      Eigen::Vector3d(range_guess, first.azimuth, first.elevation));
  e_r_ = shared_.RangeScale(range_guess);
  if (Status s = Start(uav, relative, PriorVelocity(options_, uav, relative));
      !s.ok()) {
    return s;
  }
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

Status MscEkf::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(kMsc);
  const double dt = motion.dt;
  if (!std::isfinite(dt) || dt < 0.0 || !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return NonFinite(kMsc, "UAV motion");
  }
  // Exact: y to (d, d_dot), the object at constant velocity and the UAV by
  // its known motion -- d' = d + d_dot dt - a dt^2 / 2, d_dot' = d_dot -
  // a dt -- and back.
  const Eigen::Vector3d a = motion.acceleration;
  auto transition = [&](const auto& y) {
    using T = typename std::decay_t<decltype(y)>::Scalar;
    MscVector<T> q = RelativeOfMsc(y);
    q.template head<3>() += q.template tail<3>() * T(dt);
    for (int i = 0; i < 3; ++i) {
      q(i) -= T(0.5 * a(i) * dt * dt);
      q(3 + i) -= T(a(i) * dt);
    }
    return MscOfRelative(q);
  };
  Vector6 y;
  const Matrix6 F = MscJacobianOf(transition, y_, &y);
  // The motion noise on (d, d_dot) mapped into y at the prediction.
  const Vector6 q_after = RelativeOfMsc<double>(y);
  const Matrix6 G =
      MscJacobianOf([](const auto& v) { return MscOfRelative(v); }, q_after);
  Matrix6 P =
      F * P_ * F.transpose() + G * motion_.belief().Noise(dt) * G.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  y(3) = WrapAngle(y(3));
  if (!y.allFinite() || !P.allFinite()) {
    return NonFinite(kMsc, "state after predict");
  }
  if (Status s = CheckRangeEstimate(kMsc, 1.0 / y(5), shared_.min_range,
                                    "after predict");
      !s.ok() || !(y(5) > 0.0)) {
    return s.ok() ? Status::Error(FailureCode::kRangeBelowMinimum,
                                  "msc_ekf: inverse range not positive "
                                  "after predict")
                  : s;
  }
  y_ = y;
  P_ = P;
  reference_.position =
      motion.start.position + motion.start.velocity * dt + 0.5 * a * (dt * dt);
  reference_.velocity = motion.start.velocity + a * dt;
  return Status::Ok();
}

Status MscEkf::Update(const UavState& uav, const Bearing& measurement) {
  if (!initialized_) return NotInitialized(kMsc);
  if (Status s = CheckFiniteBearing(kMsc, measurement, "measurement");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite() || !uav.velocity.allFinite()) {
    return NonFinite(kMsc, "UAV state");
  }
  // y is relative to the UAV of its last step; carried to this one first.
  Rereference(uav);
  // The bearing is measured directly: H selects (theta, phi).
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H(0, 3) = 1.0;
  H(1, 4) = 1.0;
  const double range = 1.0 / y_(5);
  const Eigen::Matrix2d R = bearing_.Covariance(range);
  const Eigen::Vector2d nu = BearingModel::Innovation(
      measurement, Eigen::Vector2d(y_(3), y_(4)));  // eq 25
  const Eigen::Matrix<double, 2, 6> HP = H * P_;
  const Eigen::Matrix2d S = HP * H.transpose() + R;
  innovation_ = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(kMsc, "innovation covariance");
  }
  const Eigen::Matrix<double, 6, 2> K = S_llt.solve(HP).transpose();
  Vector6 y = y_ + K * nu;
  const Matrix6 I_KH = Matrix6::Identity() - K * H;  // Joseph form
  Matrix6 P = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  y(3) = WrapAngle(y(3));
  if (!y.allFinite() || !P.allFinite()) {
    return NonFinite(kMsc, "state after update");
  }
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(kMsc, "covariance after update");
  }
  if (!(y(5) > 0.0) || 1.0 / y(5) < shared_.min_range) {
    return Status::Error(FailureCode::kRangeBelowMinimum,
                         "msc_ekf: inverse range not above 0 and below "
                         "1 / min_range after update");
  }
  y_ = y;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

Status MscEkf::Reinitialize(const UavState& uav,
                            const Eigen::Vector3d& inertial_point) {
  return ReinitializeState(
      uav, inertial_point,
      PriorVelocity(options_, uav, inertial_point - uav.position));
}

Status MscEkf::ReinitializeState(const UavState& uav,
                                 const Eigen::Vector3d& position,
                                 const Eigen::Vector3d& velocity) {
  if (!initialized_) return NotInitialized(kMsc);
  if (Status s = CheckStateReinitialization(kMsc, uav.position, position,
                                            velocity, shared_.min_range);
      !s.ok()) {
    return s;
  }
  const Eigen::Vector3d relative = position - uav.position;
  return Start(uav, relative, velocity);
}

NativeEstimate MscEkf::Native() const { return {y_, P_, kMscAngles}; }

// The UAV y refers to (the last step's), not the caller's: the estimate
// does not move with a caller's UAV.
Eigen::Vector3d MscEkf::InertialPosition(const UavState&) const {
  return reference_.position + RelativeOfMsc<double>(y_).head<3>();
}

Eigen::Vector3d MscEkf::InertialVelocity(const UavState&) const {
  return reference_.velocity + RelativeOfMsc<double>(y_).tail<3>();
}

Eigen::Matrix<double, 6, 6> MscEkf::InertialStateCovariance(
    const UavState&) const {
  const Matrix6 J = ToRelativeJacobian(y_);
  const Matrix6 P = J * P_ * J.transpose();
  return 0.5 * (P + P.transpose());
}

Eigen::Matrix3d MscEkf::InertialCovariance(const UavState& uav) const {
  return InertialStateCovariance(uav).topLeftCorner<3, 3>();
}

Eigen::Vector3d MscEkf::NativeOf(const UavState& uav,
                                 const Eigen::Vector3d& object) const {
  return NativeOfState(uav, object, Eigen::Vector3d::Zero()).head<3>();
}

NativeVector MscEkf::NativeOfState(const UavState& uav,
                                   const Eigen::Vector3d& position,
                                   const Eigen::Vector3d& velocity) const {
  Vector6 q;
  q << position - uav.position, velocity - uav.velocity;
  return NativeVector(FromRelative(q));
}

}  // namespace avoidlab
