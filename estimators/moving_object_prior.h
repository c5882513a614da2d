#pragma once

// The moving-state filters' model of the object, built from
// [estimator.moving_object] (moving_object_options.h) and shared by every
// filter of a moving state so that each algorithm runs on the same models:
// the motion model it believes, its bearing model, and the prior of the
// object's velocity at the first line of sight.

#include <Eigen/Core>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/moving_object_options.h"
#include "avoidlab/plant/object_motion.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

// constant_velocity, or nearly_constant_velocity with the options' q.
ObjectMotionModel MotionBelief(const MovingObjectOptions& options);

// eq 16-17 with the shared m0, delta, w_v, or the options' constant sigma.
BearingModel MakeBearingModel(const EstimatorBeliefs& shared,
                              const MovingObjectOptions& options);

// The velocity prior for an object first seen at relative = p - X from
// the UAV `uav`: speed_guess along the prior's direction (towards the UAV
// along the line of sight, or level at course_deg from the UAV's heading),
// speed_sigma along its horizontal part, the course's spread across it
// (speed_guess times course_sigma_deg in radians, at least speed_sigma),
// vertical_speed_sigma (or speed_sigma) vertically.
Eigen::Vector3d PriorVelocity(const MovingObjectOptions& options,
                              const UavState& uav,
                              const Eigen::Vector3d& relative);
// With prior_shape = uniform_speed_course the two are the mean and
// covariance of that draw (its course centred on UniformPriorDirection).
Eigen::Matrix3d PriorVelocityCovariance(const MovingObjectOptions& options,
                                        const UavState& uav,
                                        const Eigen::Vector3d& relative);
// The direction the uniform_speed_course prior's course is centred on
// (unit, level): the UAV's heading plus course_deg, or along the first
// line of sight towards the UAV.
Eigen::Vector3d UniformPriorDirection(const MovingObjectOptions& options,
                                      const UavState& uav,
                                      const Eigen::Vector3d& relative);

// The prior of x = [p; v] for an object at relative = p - X with e_R = e_r:
// eq 19 mapped into Cartesian coordinates on the position, the velocity
// prior on the velocity, uncorrelated.
Eigen::Matrix<double, 6, 6> PriorStateCovariance(
    const EstimatorBeliefs& shared, const MovingObjectOptions& options,
    const UavState& uav, const Eigen::Vector3d& relative, double e_r);

}  // namespace avoidlab
