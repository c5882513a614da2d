#include "avoidlab/estimators/cv_ekf.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/moving_object_prior.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {
namespace {

constexpr std::string_view kName = "cv_ekf";

}  // namespace

CvEkf::CvEkf(const EstimatorBeliefs& shared, const MovingObjectOptions& options)
    : shared_(shared),
      options_(options),
      motion_(MotionBelief(options)),
      bearing_(MakeBearingModel(shared, options)) {}

Status CvEkf::Start(const UavState& uav, const Eigen::Vector3d& relative) {
  // eq 19 mapped on the position, the velocity prior (moving_object_prior.h).
  const Matrix6 P =
      PriorStateCovariance(shared_, options_, uav, relative, e_r_);
  if (!IsPositiveDefinite(P)) {
    return Status::Error(FailureCode::kNotPositiveDefinite,
                         "cv_ekf: initial covariance not positive definite "
                         "(first bearing on the vertical?)");
  }
  x_.head<3>() = uav.position + relative;
  x_.tail<3>() = PriorVelocity(options_, uav, relative);
  P_ = P;
  return Status::Ok();
}

Status CvEkf::Initialize(const UavState& uav, const Bearing& first,
                         double range_guess) {
  if (Status s = CheckFiniteBearing(kName, first, "first bearing"); !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(kName, "UAV position");
  if (Status s = CheckRangeGuess(kName, range_guess, shared_.min_range);
      !s.ok()) {
    return s;
  }
  // eq 18 in Cartesian form: the range guess along the first bearing.
  const Eigen::Vector3d relative = SphericalToCartesian<double>(
      Eigen::Vector3d(range_guess, first.azimuth, first.elevation));
  e_r_ = shared_.RangeScale(range_guess);
  if (Status s = Start(uav, relative); !s.ok()) return s;
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

Status CvEkf::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(kName);
  if (!std::isfinite(motion.dt) || motion.dt < 0.0 ||
      !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return Status::Error(FailureCode::kNonFinite, "cv_ekf: invalid UAV motion");
  }
  Vector6 x = x_;
  Matrix6 P = P_;
  motion_.Predict(motion.dt, x, P);
  const Eigen::Vector3d uav_after =
      motion.start.position + motion.start.velocity * motion.dt +
      0.5 * motion.acceleration * (motion.dt * motion.dt);
  if (Status s = CheckRangeEstimate(kName, (x.head<3>() - uav_after).norm(),
                                    shared_.min_range, "after predict");
      !s.ok()) {
    return s;
  }
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(kName, "state after predict");
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

Status CvEkf::Update(const UavState& uav, const Bearing& measurement) {
  if (!initialized_) return NotInitialized(kName);
  if (Status s = CheckFiniteBearing(kName, measurement, "measurement");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(kName, "UAV position");
  const Eigen::Vector3d d = x_.head<3>() - uav.position;
  const double range = d.norm();
  if (Status s =
          CheckRangeEstimate(kName, range, shared_.min_range, "before update");
      !s.ok()) {
    return s;
  }
  if (!(d.head<2>().norm() > 0.0)) {
    return Status::Error(FailureCode::kInvalidState,
                         "cv_ekf: estimated line of sight is vertical, "
                         "azimuth undefined");
  }
  // H = [d(theta, phi)/dp, 0]: the bearing sees the position only.
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H.leftCols<3>() = bearing_.Jacobian(d);
  const Eigen::Matrix2d R = bearing_.Covariance(range);
  const Eigen::Vector2d nu =
      BearingModel::Innovation(measurement, bearing_.Predict(d));  // eq 25
  const Eigen::Matrix<double, 2, 6> HP = H * P_;
  const Eigen::Matrix2d S = HP * H.transpose() + R;
  innovation_ = {nu, S, true, false};
  const Eigen::LLT<Eigen::Matrix2d> S_llt(S);
  if (!S.allFinite() || S_llt.info() != Eigen::Success) {
    return NotPositiveDefinite(kName, "innovation covariance");
  }
  const Eigen::Matrix<double, 6, 2> K = S_llt.solve(HP).transpose();  // eq 24
  const Vector6 x = x_ + K * nu;
  const Matrix6 I_KH = Matrix6::Identity() - K * H;  // eq 26, Joseph form
  Matrix6 P = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();
  P = 0.5 * (P + P.transpose()).eval();
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(kName, "state after update");
  }
  if (!IsPositiveDefinite(P)) {
    return Status::Error(FailureCode::kNotPositiveDefinite,
                         "cv_ekf: covariance not positive definite after "
                         "update");
  }
  if (Status s = CheckRangeEstimate(kName, (x.head<3>() - uav.position).norm(),
                                    shared_.min_range, "after update");
      !s.ok()) {
    return s;
  }
  x_ = x;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

Status CvEkf::Reinitialize(const UavState& uav,
                           const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized(kName);
  if (!inertial_point.allFinite() || !uav.position.allFinite()) {
    return NonFinite(kName, "re-initialisation point");
  }
  const Eigen::Vector3d relative = inertial_point - uav.position;
  if (Status s =
          CheckReinitializationRange(kName, relative.norm(), shared_.min_range);
      !s.ok()) {
    return s;
  }
  return Start(uav, relative);
}

Status CvEkf::SetState(const Vector6& x, const Matrix6& P) {
  if (!initialized_) return NotInitialized(kName);
  if (!x.allFinite()) return NonFinite(kName, "state to set");
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(kName, "covariance to set");
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

NativeVector CvEkf::NativeOfState(const UavState&,
                                  const Eigen::Vector3d& position,
                                  const Eigen::Vector3d& velocity) const {
  NativeVector x(6);
  x << position, velocity;
  return x;
}

}  // namespace avoidlab
