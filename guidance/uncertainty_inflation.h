#pragma once

// Uncertainty-aware guidance: the safety radius an object is avoided with,
// inflated by z-scores of its estimate's spread in the directions that move
// its collision cone (after DAIDALUS's sensor-uncertainty mitigation for
// DO-365B): the position's std across the line of sight r, and for a moving
// object the velocity's std across it carried over the time to the closest
// approach t*,
//   d' = d + z_p sigma_p + z_v sigma_v t*,
// sigma the square root of the largest eigenvalue of the covariance
// projected on the plane perpendicular to r. With z_p = z_v = 0, d' = d.

#include <Eigen/Core>

namespace avoidlab {

// sqrt of the largest eigenvalue of P projected on the plane perpendicular
// to r (r != 0) [units of sqrt P].
double CrossRangeStd(const Eigen::Matrix3d& P, const Eigen::Vector3d& r);

// d' above: `position_covariance` [m^2], `velocity_covariance` [m^2/s^2],
// `t_closest` [s] (negative counts as 0).
double InflatedSafetyRadius(double d, const Eigen::Vector3d& r,
                            const Eigen::Matrix3d& position_covariance,
                            const Eigen::Matrix3d& velocity_covariance,
                            double t_closest, double z_position,
                            double z_velocity);

}  // namespace avoidlab
