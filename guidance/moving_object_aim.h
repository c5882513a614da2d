#pragma once

// The aiming vector against an object that moves: the collision cone holds
// for the relative velocity V - V_ob (Chakravarthy & Ghose 1998), so the
// UAV is steered to the velocity that puts V - V_ob on the chosen tangent.
// The UAV's forward speed u = V_x is fixed (only a_y, a_z are commanded),
// so with t the unit vector UAV -> tangent point of the relative geometry
//   V_des = V_ob + lambda t,  lambda = (u - V_ob,x) / t_x  (V_des,x = u),
// and the UAV meets the tangent point, which has moved by V_ob tau, after
// tau = |tangent| / lambda = tangent_x / (u - V_ob,x): the aiming vector is
//   rho = tangent + V_ob tau  (= V_des tau, rho_x / u = tau).
// A still object gives rho = tangent, the paper's aim.

#include <Eigen/Core>
#include <optional>

namespace avoidlab {

// `tangent`: UAV -> tangent point; `object_velocity`: V_ob [m/s];
// `forward_speed`: u [m/s]. nullopt when no such velocity exists ahead
// (tangent_x <= 0 or u <= V_ob,x): the caller keeps the still-object aim.
std::optional<Eigen::Vector3d> MovingObjectAim(
    const Eigen::Vector3d& tangent, const Eigen::Vector3d& object_velocity,
    double forward_speed);

}  // namespace avoidlab
