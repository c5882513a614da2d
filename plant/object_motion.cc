#include "avoidlab/plant/object_motion.h"

#include <cmath>

namespace avoidlab {

Eigen::Matrix<double, 6, 6> ObjectMotionModel::Transition(double dt) const {
  Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Identity();
  if (moves()) F.topRightCorner<3, 3>() = dt * Eigen::Matrix3d::Identity();
  return F;
}

Eigen::Matrix<double, 6, 6> ObjectMotionModel::Noise(double dt) const {
  Eigen::Matrix<double, 6, 6> Q = Eigen::Matrix<double, 6, 6>::Zero();
  if (motion != ObjectMotion::kNearlyConstantVelocity) return Q;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  Q.topLeftCorner<3, 3>() = q * dt * dt * dt / 3.0 * I;
  Q.topRightCorner<3, 3>() = q * dt * dt / 2.0 * I;
  Q.bottomLeftCorner<3, 3>() = q * dt * dt / 2.0 * I;
  Q.bottomRightCorner<3, 3>() = q * dt * I;
  return Q;
}

void ObjectMotionModel::Advance(double dt,
                                const Eigen::Matrix<double, 6, 1>& normals,
                                Eigen::Vector3d& p, Eigen::Vector3d& v) const {
  if (!moves()) return;
  p += v * dt;
  if (motion != ObjectMotion::kNearlyConstantVelocity) return;
  // The Cholesky factor of one axis's [dt^3/3 dt^2/2; dt^2/2 dt] q:
  // [sqrt(dt^3/3) 0; sqrt(3 dt)/2 sqrt(dt)/2] sqrt(q).
  const double s = std::sqrt(q);
  const double l11 = s * std::sqrt(dt * dt * dt / 3.0);
  const double l21 = s * std::sqrt(3.0 * dt) / 2.0;
  const double l22 = s * std::sqrt(dt) / 2.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double n_p = normals(2 * axis), n_v = normals(2 * axis + 1);
    p(axis) += l11 * n_p;
    v(axis) += l21 * n_p + l22 * n_v;
  }
}

Eigen::Matrix<double, 6, 1> ObjectMotionNormals(const RandomStreams& streams,
                                                int object, long long step) {
  Eigen::Matrix<double, 6, 1> n;
  for (int i = 0; i < 6; ++i) {
    n(i) = streams.Normal(
        Stream::kObjectMotion, static_cast<std::uint64_t>(object),
        static_cast<std::uint64_t>(step), static_cast<std::uint64_t>(i));
  }
  return n;
}

}  // namespace avoidlab
