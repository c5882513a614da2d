// The moving-state filters' velocity prior (moving_object_prior.h): the
// uniform speed-and-course shape's mean and covariance against a
// quadrature of the draw, the particle filter drawing that shape exactly,
// and the options' check of the speed range.

#include "avoidlab/estimators/moving_object_prior.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "avoidlab/estimators/cv_particle_filter.h"

namespace avoidlab {
namespace {

constexpr double kPriorDegree = std::numbers::pi / 180.0;

MovingObjectOptions UniformHeadOn() {
  MovingObjectOptions o;
  o.prior_frame = VelocityPriorFrame::kOwnshipHeading;
  o.course_deg = 180.0;
  o.prior_shape = VelocityPriorShape::kUniformSpeedCourse;
  o.speed_min = 5.0;
  o.speed_max = 15.0;
  o.course_spread_deg = 80.0;
  o.vertical_speed_sigma = 0.5;
  return o;
}

UavState HeadingNorthEast() {
  UavState uav;
  uav.velocity = {10.0, 10.0, 0.0};
  return uav;
}

TEST(VelocityPrior, UniformShapeMomentsMatchAQuadratureOfTheDraw) {
  const MovingObjectOptions o = UniformHeadOn();
  const UavState uav = HeadingNorthEast();
  const Eigen::Vector3d relative(800.0, 300.0, 20.0);
  // The midpoint rule over speed and course, in the UAV's heading frame
  // turned by course_deg.
  const double heading =
      std::atan2(uav.velocity.y(), uav.velocity.x()) + o.course_deg * kPriorDegree;
  constexpr int kSteps = 600;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (int i = 0; i < kSteps; ++i) {
    const double s =
        o.speed_min + (o.speed_max - o.speed_min) * (i + 0.5) / kSteps;
    for (int j = 0; j < kSteps; ++j) {
      const double c = heading + o.course_spread_deg * kPriorDegree *
                                     (2.0 * (j + 0.5) / kSteps - 1.0);
      const Eigen::Vector3d v(s * std::cos(c), s * std::sin(c), 0.0);
      mean += v;
      second += v * v.transpose();
    }
  }
  mean /= kSteps * kSteps;
  Eigen::Matrix3d covariance =
      second / (kSteps * kSteps) - mean * mean.transpose();
  covariance(2, 2) = o.vertical_speed_sigma * o.vertical_speed_sigma;
  EXPECT_LT((PriorVelocity(o, uav, relative) - mean).norm(), 1e-4)
      << PriorVelocity(o, uav, relative).transpose() << " vs "
      << mean.transpose();
  EXPECT_LT((PriorVelocityCovariance(o, uav, relative) - covariance).norm(),
            1e-3)
      << PriorVelocityCovariance(o, uav, relative) << "\nvs\n"
      << covariance;
}

TEST(VelocityPrior, UniformShapeAlongTheLineOfSightPointsAtTheUav) {
  MovingObjectOptions o = UniformHeadOn();
  o.prior_frame = VelocityPriorFrame::kLineOfSight;
  const Eigen::Vector3d relative(600.0, -800.0, 0.0);
  const Eigen::Vector3d v = PriorVelocity(o, UavState{}, relative);
  EXPECT_LT((v.normalized() + relative.normalized()).norm(), 1e-12);
}

TEST(VelocityPrior, ParticleFilterDrawsTheUniformShapeExactly) {
  EstimatorBeliefs shared;
  shared.random_key = {3, 5, 0};
  ParticleFilterOptions particles;
  particles.particles = 4000;
  const MovingObjectOptions o = UniformHeadOn();
  CvParticleFilter pf(shared, particles, o);
  const UavState uav = HeadingNorthEast();
  ASSERT_TRUE(pf.Initialize(uav, {0.3, 0.02}, 900.0).ok());
  const double heading =
      std::atan2(uav.velocity.y(), uav.velocity.x()) + o.course_deg * kPriorDegree;
  const Eigen::Vector2d centre(std::cos(heading), std::sin(heading));
  const double least_cos = std::cos(o.course_spread_deg * kPriorDegree);
  for (const CvParticleFilter::Vector6& x : pf.particles()) {
    const Eigen::Vector2d horizontal = x.segment<2>(3);
    const double speed = horizontal.norm();
    EXPECT_GE(speed, o.speed_min - 1e-9);
    EXPECT_LE(speed, o.speed_max + 1e-9);
    EXPECT_GE(horizontal.dot(centre) / speed, least_cos - 1e-9);
  }
  // The draw's mean is the prior's, to its sampling error (the along std
  // 3.3 m/s over sqrt 4000: 0.05 m/s).
  const Eigen::Vector3d prior =
      PriorVelocity(o, uav, pf.InertialPosition(uav) - uav.position);
  EXPECT_LT((pf.InertialVelocity(uav) - prior).norm(), 0.4)
      << pf.InertialVelocity(uav).transpose() << " vs " << prior.transpose();
}

TEST(VelocityPrior, SpeedRangeInvertedNamesBothKeys) {
  MovingObjectOptions o = UniformHeadOn();
  o.speed_min = 20.0;
  const Status s = o.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("estimator.moving_object.speed_min"),
            std::string::npos)
      << s.reason();
  EXPECT_NE(s.reason().find("speed_max"), std::string::npos) << s.reason();
}

}  // namespace
}  // namespace avoidlab
