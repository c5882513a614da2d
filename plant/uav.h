#pragma once

// UAV point-mass kinematics (paper Problem Formulation): X' = V, V' = a with
// a_x = 0 (constant forward speed) and a per-axis acceleration limit.

#include <Eigen/Core>

#include "avoidlab/common/fields.h"

namespace avoidlab {

struct UavState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // X in F_I [m]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // V in F_I [m/s]
};

struct UavOptions {
  // Per-axis limit on the lateral accelerations a_y, a_z (paper: +-20 m/s^2).
  double acceleration_limit = 20.0;

  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "uav"); }
};

// Enforces a_x = 0 and the per-axis limit.
Eigen::Vector3d LimitAcceleration(const Eigen::Vector3d& command,
                                  double acceleration_limit);

// Exact motion over dt under a constant acceleration.
UavState PropagateUav(const UavState& uav, const Eigen::Vector3d& acceleration,
                      double dt);

}  // namespace avoidlab
