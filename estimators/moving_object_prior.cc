#include "avoidlab/estimators/moving_object_prior.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace avoidlab {

ObjectMotionModel MotionBelief(const MovingObjectOptions& o) {
  return o.motion == MovingBelief::kConstantVelocity
             ? ObjectMotionModel{ObjectMotion::kConstantVelocity, 0.0}
             : ObjectMotionModel{ObjectMotion::kNearlyConstantVelocity, o.q};
}

BearingModel MakeBearingModel(const EstimatorBeliefs& shared,
                              const MovingObjectOptions& o) {
  return BearingModel(o.noise_model, shared.m0, shared.delta,
                      shared.width_of_view_rad(),
                      o.sigma_deg * std::numbers::pi / 180.0);
}

namespace {

// The prior's horizontal direction (unit, level).
Eigen::Vector3d PriorDirection(const MovingObjectOptions& o,
                               const UavState& uav,
                               const Eigen::Vector3d& relative) {
  if (o.prior_frame == VelocityPriorFrame::kOwnshipHeading) {
    const double course = std::atan2(uav.velocity.y(), uav.velocity.x()) +
                          o.course_deg * std::numbers::pi / 180.0;
    return {std::cos(course), std::sin(course), 0.0};
  }
  const Eigen::Vector3d u = relative.normalized();
  const Eigen::Vector3d along(u.x(), u.y(), 0.0);
  return along.norm() > 0.0 ? along.normalized() : Eigen::Vector3d::UnitX();
}

// The moments of s (cos c, sin c) for s uniform in [lo, hi] and c uniform
// in [-a, a]: E[s] E[cos c], and the variances along and across.
struct UniformSpeedCourseMoments {
  double mean_along, var_along, var_across;
};

UniformSpeedCourseMoments MomentsOf(const MovingObjectOptions& o) {
  const double lo = o.speed_min, hi = o.speed_max;
  const double a = o.course_spread_deg * std::numbers::pi / 180.0;
  const double mean_speed = 0.5 * (lo + hi);
  const double mean_square_speed = (lo * lo + lo * hi + hi * hi) / 3.0;
  const double mean_cos = a > 0.0 ? std::sin(a) / a : 1.0;
  const double mean_cos2 = a > 0.0 ? 0.5 + std::sin(2.0 * a) / (4.0 * a) : 1.0;
  const double mean_along = mean_speed * mean_cos;
  return {mean_along, mean_square_speed * mean_cos2 - mean_along * mean_along,
          mean_square_speed * (1.0 - mean_cos2)};
}

}  // namespace

Eigen::Vector3d UniformPriorDirection(const MovingObjectOptions& o,
                                      const UavState& uav,
                                      const Eigen::Vector3d& relative) {
  // Towards the UAV, level, in the line-of-sight frame.
  const Eigen::Vector3d along = PriorDirection(o, uav, relative);
  return o.prior_frame == VelocityPriorFrame::kOwnshipHeading ? along : -along;
}

Eigen::Vector3d PriorVelocity(const MovingObjectOptions& o, const UavState& uav,
                              const Eigen::Vector3d& relative) {
  if (o.prior_shape == VelocityPriorShape::kUniformSpeedCourse) {
    return MomentsOf(o).mean_along * UniformPriorDirection(o, uav, relative);
  }
  if (o.prior_frame == VelocityPriorFrame::kOwnshipHeading) {
    return o.speed_guess * PriorDirection(o, uav, relative);
  }
  return -o.speed_guess * relative.normalized();
}

Eigen::Matrix3d PriorVelocityCovariance(const MovingObjectOptions& o,
                                        const UavState& uav,
                                        const Eigen::Vector3d& relative) {
  const Eigen::Vector3d along = PriorDirection(o, uav, relative);
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(along);
  const double s_up =
      o.vertical_speed_sigma > 0.0 ? o.vertical_speed_sigma : o.speed_sigma;
  const double s_across =
      std::max(o.speed_sigma,
               o.speed_guess * o.course_sigma_deg * std::numbers::pi / 180.0);
  double var_along = o.speed_sigma * o.speed_sigma;
  double var_across = s_across * s_across;
  if (o.prior_shape == VelocityPriorShape::kUniformSpeedCourse) {
    const UniformSpeedCourseMoments m = MomentsOf(o);
    var_along = m.var_along;
    var_across = m.var_across;
  }
  return var_along * along * along.transpose() +
         var_across * across * across.transpose() +
         s_up * s_up * Eigen::Vector3d::UnitZ() *
             Eigen::Vector3d::UnitZ().transpose();
}

Eigen::Matrix<double, 6, 6> PriorStateCovariance(
    const EstimatorBeliefs& shared, const MovingObjectOptions& o,
    const UavState& uav, const Eigen::Vector3d& relative, double e_r) {
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  P.topLeftCorner<3, 3>() = shared.CartesianPrior(relative, e_r);  // eq 19
  P.bottomRightCorner<3, 3>() = PriorVelocityCovariance(o, uav, relative);
  return P;
}

}  // namespace avoidlab
