#include "avoidlab/estimators/gaussian_moving_filter.h"

#include <cmath>

#include "avoidlab/estimators/estimator_checks.h"
#include "avoidlab/estimators/moving_object_prior.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

GaussianMovingFilter::GaussianMovingFilter(const EstimatorBeliefs& shared,
                                           const MovingObjectOptions& options)
    : shared_(shared),
      options_(options),
      motion_(MotionBelief(options)),
      bearing_(MakeBearingModel(shared, options)) {}

Status GaussianMovingFilter::Start(const UavState& uav,
                                   const Eigen::Vector3d& relative,
                                   const Eigen::Vector3d& velocity) {
  // eq 19 mapped on the position, the velocity prior (moving_object_prior.h).
  const Matrix6 P =
      PriorStateCovariance(shared_, options_, uav, relative, e_r_);
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(
        name(), "initial covariance (first bearing on the vertical?)");
  }
  x_.head<3>() = uav.position + relative;
  x_.tail<3>() = velocity;
  P_ = P;
  return Status::Ok();
}

Status GaussianMovingFilter::Initialize(const UavState& uav,
                                        const Bearing& first,
                                        double range_guess) {
  if (Status s = CheckFiniteBearing(name(), first, "first bearing"); !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(name(), "UAV position");
  if (Status s = CheckRangeGuess(name(), range_guess, shared_.min_range);
      !s.ok()) {
    return s;
  }
  // eq 18 in Cartesian form: the range guess along the first bearing.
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

Status GaussianMovingFilter::Predict(const UavMotion& motion) {
  if (!initialized_) return NotInitialized(name());
  if (!std::isfinite(motion.dt) || motion.dt < 0.0 ||
      !motion.start.position.allFinite() ||
      !motion.start.velocity.allFinite() || !motion.acceleration.allFinite()) {
    return NonFinite(name(), "UAV motion");
  }
  // The motion model is linear: F x, F P F^T + Q exactly (the unscented
  // prediction of its sigma points too).
  Vector6 x = x_;
  Matrix6 P = P_;
  motion_.Predict(motion.dt, x, P);
  const Eigen::Vector3d uav_after =
      motion.start.position + motion.start.velocity * motion.dt +
      0.5 * motion.acceleration * (motion.dt * motion.dt);
  if (Status s = CheckRangeEstimate(name(), (x.head<3>() - uav_after).norm(),
                                    shared_.min_range, "after predict");
      !s.ok()) {
    return s;
  }
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(name(), "state after predict");
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

Status GaussianMovingFilter::Update(const UavState& uav,
                                    const Bearing& measurement) {
  if (!initialized_) return NotInitialized(name());
  if (Status s = CheckFiniteBearing(name(), measurement, "measurement");
      !s.ok()) {
    return s;
  }
  if (!uav.position.allFinite()) return NonFinite(name(), "UAV position");
  const Eigen::Vector3d d = x_.head<3>() - uav.position;
  const double range = d.norm();
  if (Status s =
          CheckRangeEstimate(name(), range, shared_.min_range, "before update");
      !s.ok()) {
    return s;
  }
  if (!(d.head<2>().norm() > 0.0)) {
    return Status::Error(
        FailureCode::kInvalidState,
        fmt::format("{}: estimated line of sight is vertical, azimuth "
                    "undefined",
                    name()));
  }
  Vector6 x = x_;
  Matrix6 P = P_;
  if (Status s = Correct(uav, measurement, range, x, P); !s.ok()) return s;
  if (!x.allFinite() || !P.allFinite()) {
    return NonFinite(name(), "state after update");
  }
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(name(), "covariance after update");
  }
  if (Status s = CheckRangeEstimate(name(), (x.head<3>() - uav.position).norm(),
                                    shared_.min_range, "after update");
      !s.ok()) {
    return s;
  }
  x_ = x;
  P_ = P;
  innovation_.applied = true;
  return Status::Ok();
}

Status GaussianMovingFilter::Reinitialize(
    const UavState& uav, const Eigen::Vector3d& inertial_point) {
  return ReinitializeState(
      uav, inertial_point,
      PriorVelocity(options_, uav, inertial_point - uav.position));
}

Status GaussianMovingFilter::ReinitializeState(
    const UavState& uav, const Eigen::Vector3d& position,
    const Eigen::Vector3d& velocity) {
  if (!initialized_) return NotInitialized(name());
  if (Status s = CheckStateReinitialization(name(), uav.position, position,
                                            velocity, shared_.min_range);
      !s.ok()) {
    return s;
  }
  const Eigen::Vector3d relative = position - uav.position;
  return Start(uav, relative, velocity);
}

Status GaussianMovingFilter::SetState(const Vector6& x, const Matrix6& P) {
  if (!initialized_) return NotInitialized(name());
  if (!x.allFinite()) return NonFinite(name(), "state to set");
  if (!IsPositiveDefinite(P)) {
    return NotPositiveDefinite(name(), "covariance to set");
  }
  x_ = x;
  P_ = P;
  return Status::Ok();
}

NativeVector GaussianMovingFilter::NativeOfState(
    const UavState&, const Eigen::Vector3d& position,
    const Eigen::Vector3d& velocity) const {
  NativeVector x(6);
  x << position, velocity;
  return x;
}

}  // namespace avoidlab
