#include "avoidlab/estimators/cartesian_ekf.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/estimators/bearing_update.h"
#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

CartesianEkf::CartesianEkf(const EstimatorBeliefs& options,
                           const CartesianEkfOptions& cartesian)
    : options_(options),
      cartesian_(cartesian),
      motion_(cartesian.q_position),
      bearing_(BearingModel::RangeDependent(options.m0, options.delta,
                                            options.width_of_view_rad())),
      relative_frame_(cartesian.frame == CartesianFrame::kRelative) {}

Eigen::Vector3d CartesianEkf::RelativeOf(
    const Eigen::Vector3d& x, const Eigen::Vector3d& uav_position) const {
  return relative_frame_ ? x : Eigen::Vector3d(x - uav_position);
}

Eigen::Matrix3d CartesianEkf::InitialCovariance(
    const Eigen::Vector3d& relative) const {
  return MappedPrior(relative, e_r_);
}

Eigen::Matrix3d CartesianEkf::MappedPrior(const Eigen::Vector3d& relative,
                                          double e_r) const {
  return options_.CartesianPrior(relative, e_r);  // eq 19, J P0 J^T
}

Eigen::Matrix2d CartesianEkf::MeasurementCovariance(double range) const {
  // eq 28 with m_k of eq 16 at the filter's own range estimate
  // (docs/NOTES.md §5).
  return bearing_.Covariance(range);
}

Status CartesianEkf::Initialize(const UavState& uav, const Bearing& first,
                                double range_guess) {
  if (Status s = CheckFiniteBearing("cartesian_ekf", first, "first bearing");
      !s.ok())
    return s;
  if (!uav.position.allFinite()) {
    return NonFinite("cartesian_ekf", "UAV position");
  }
  if (Status s =
          CheckRangeGuess("cartesian_ekf", range_guess, options_.min_range);
      !s.ok())
    return s;
  // eq 18 in Cartesian form: range guess along the first bearing (eq 7).
  const Eigen::Vector3d relative = SphericalToCartesian<double>(
      Eigen::Vector3d(range_guess, first.azimuth, first.elevation));
  const double e_r = options_.RangeScale(range_guess);
  const Eigen::Matrix3d P = MappedPrior(relative, e_r);  // eq 19
  if (!IsPositiveDefinite(P)) {
    return Status::Error(
        FailureCode::kNotPositiveDefinite,
        "cartesian_ekf: initial covariance not positive definite (first "
        "bearing on the vertical?)");
  }
  x_ = relative_frame_ ? relative : Eigen::Vector3d(uav.position + relative);
  P_ = P;
  e_r_ = e_r;
  initialized_ = true;
  innovation_ = {};
  return Status::Ok();
}

Status CartesianEkf::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized("cartesian_ekf");
  if (!std::isfinite(motion.dt) || motion.dt < 0.0 ||
      !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return Status::Error(FailureCode::kNonFinite,
                         "cartesian_ekf: invalid UAV motion");
  }
  const double dt = motion.dt;
  // UAV displacement over the interval, exact for a constant acceleration.
  const Eigen::Vector3d displacement =
      motion.start.velocity * dt + 0.5 * motion.acceleration * (dt * dt);
  // Inertial frame: X_ob' = 0. Relative frame: (X_ob - X)' = -V.
  Eigen::Vector3d x = x_;
  if (relative_frame_) x -= displacement;
  // The transition is the identity in both frames (the static motion
  // model; the relative frame's UAV displacement above).
  Eigen::Matrix3d P = P_;
  motion_.Predict(dt, x, P);
  const double range =
      RelativeOf(x, motion.start.position + displacement).norm();
  if (Status s = CheckRangeEstimate("cartesian_ekf", range, options_.min_range,
                                    "after predict");
      !s.ok()) {
    return s;
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

Status CartesianEkf::Update(const UavState& uav, const Bearing& measurement) {
  if (!initialized_) return NotInitialized("cartesian_ekf");
  if (Status s =
          CheckFiniteBearing("cartesian_ekf", measurement, "measurement");
      !s.ok())
    return s;
  if (!uav.position.allFinite()) {
    return NonFinite("cartesian_ekf", "UAV position");
  }
  const Eigen::Vector3d d = RelativeOf(x_, uav.position);
  const double range = d.norm();
  if (Status s = CheckRangeEstimate("cartesian_ekf", range, options_.min_range,
                                    "before update");
      !s.ok()) {
    return s;
  }
  if (!(d.head<2>().norm() > 0.0)) {
    return Status::Error(
        FailureCode::kInvalidState,
        "cartesian_ekf: estimated line of sight is vertical, azimuth "
        "undefined");
  }
  // H = d(theta, phi)/dX_ob = d(theta, phi)/d(X_ob - X) in both frames.
  Eigen::Vector3d x = x_;
  Eigen::Matrix3d P = P_;
  if (Status s = KalmanBearingUpdate<3>("cartesian_ekf", bearing_, d, range,
                                        measurement, x, P, innovation_);
      !s.ok()) {
    return s;
  }
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite("cartesian_ekf", "state after update");
  }
  if (!IsPositiveDefinite(P)) {
    return Status::Error(
        FailureCode::kNotPositiveDefinite,
        "cartesian_ekf: covariance not positive definite after update");
  }
  const double new_range = RelativeOf(x, uav.position).norm();
  if (Status s = CheckRangeEstimate("cartesian_ekf", new_range,
                                    options_.min_range, "after update");
      !s.ok()) {
    return s;
  }
  x_ = x;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

Status CartesianEkf::Reinitialize(const UavState& uav,
                                  const Eigen::Vector3d& inertial_point) {
  if (!initialized_) return NotInitialized("cartesian_ekf");
  if (!inertial_point.allFinite() || !uav.position.allFinite()) {
    return NonFinite("cartesian_ekf", "re-initialisation point");
  }
  const Eigen::Vector3d relative = inertial_point - uav.position;
  const double range = relative.norm();
  if (Status s = CheckReinitializationRange("cartesian_ekf", range,
                                            options_.min_range);
      !s.ok()) {
    return s;
  }
  // Step 6: eq 19 with the e_R of Initialize, mapped at the new point.
  const Eigen::Matrix3d P = InitialCovariance(relative);
  if (!IsPositiveDefinite(P)) {
    return Status::Error(
        FailureCode::kNotPositiveDefinite,
        "cartesian_ekf: re-initialisation covariance not positive definite "
        "(point on the vertical through the UAV?)");
  }
  x_ = relative_frame_ ? relative : inertial_point;
  P_ = P;
  return Status::Ok();
}

Status CartesianEkf::SetState(const Eigen::Vector3d& x,
                              const Eigen::Matrix3d& P) {
  if (!initialized_) return NotInitialized("cartesian_ekf");
  if (!x.allFinite()) return NonFinite("cartesian_ekf", "state to set");
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite("cartesian_ekf", "covariance to set");
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

Eigen::Vector3d CartesianEkf::NativeOf(const UavState& uav,
                                       const Eigen::Vector3d& object) const {
  return relative_frame_ ? Eigen::Vector3d(object - uav.position) : object;
}

Eigen::Vector3d CartesianEkf::InertialPosition(const UavState& uav) const {
  return relative_frame_ ? Eigen::Vector3d(uav.position + x_) : x_;
}

Eigen::Matrix3d CartesianEkf::InertialCovariance(
    const UavState& /*uav*/) const {
  // The UAV position is known exactly, so X_ob and X_ob - X share P.
  return P_;
}

}  // namespace avoidlab
