#include "avoidlab/plant/uav.h"

#include <algorithm>

namespace avoidlab {

void UavOptions::DescribeFields(FieldVisitor& v) {
  v.Real({"acceleration_limit", Positive(), "m/s^2",
          "Physical limit on |a_y| and |a_z| of the UAV (paper: 20)."},
         acceleration_limit);
}

Eigen::Vector3d LimitAcceleration(const Eigen::Vector3d& command,
                                  double acceleration_limit) {
  return {0.0, std::clamp(command.y(), -acceleration_limit, acceleration_limit),
          std::clamp(command.z(), -acceleration_limit, acceleration_limit)};
}

UavState PropagateUav(const UavState& uav, const Eigen::Vector3d& acceleration,
                      double dt) {
  UavState next;
  next.position =
      uav.position + uav.velocity * dt + 0.5 * acceleration * dt * dt;
  next.velocity = uav.velocity + acceleration * dt;
  return next;
}

}  // namespace avoidlab
