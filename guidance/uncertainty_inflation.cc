#include "avoidlab/guidance/uncertainty_inflation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace avoidlab {

double CrossRangeStd(const Eigen::Matrix3d& P, const Eigen::Vector3d& r) {
  // An orthonormal pair (e1, e2) across r, and the 2 x 2 matrix of P on it.
  const Eigen::Vector3d n = r.normalized();
  Eigen::Index i = 0;
  n.cwiseAbs().minCoeff(&i);
  const Eigen::Vector3d e1 = n.cross(Eigen::Vector3d::Unit(i)).normalized();
  const Eigen::Vector3d e2 = n.cross(e1);
  const double a = e1.dot(P * e1);
  const double b = e1.dot(P * e2);
  const double c = e2.dot(P * e2);
  const double largest =
      0.5 * (a + c) + std::sqrt(0.25 * (a - c) * (a - c) + b * b);
  return std::sqrt(std::max(largest, 0.0));
}

double InflatedSafetyRadius(double d, const Eigen::Vector3d& r,
                            const Eigen::Matrix3d& position_covariance,
                            const Eigen::Matrix3d& velocity_covariance,
                            double t_closest, double z_position,
                            double z_velocity) {
  if (!(r.squaredNorm() > 0.0)) return d;
  double inflated = d;
  if (z_position > 0.0) {
    inflated += z_position * CrossRangeStd(position_covariance, r);
  }
  if (z_velocity > 0.0) {
    inflated += z_velocity * CrossRangeStd(velocity_covariance, r) *
                std::max(t_closest, 0.0);
  }
  return inflated;
}

}  // namespace avoidlab
