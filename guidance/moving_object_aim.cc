#include "avoidlab/guidance/moving_object_aim.h"

namespace avoidlab {

std::optional<Eigen::Vector3d> MovingObjectAim(
    const Eigen::Vector3d& tangent, const Eigen::Vector3d& object_velocity,
    double forward_speed) {
  const double closing = forward_speed - object_velocity.x();
  if (!(tangent.x() > 0.0) || !(closing > 0.0)) return std::nullopt;
  const double tau = tangent.x() / closing;
  return tangent + tau * object_velocity;
}

}  // namespace avoidlab
