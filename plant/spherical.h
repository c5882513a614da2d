#pragma once

// Frames and coordinate conversions, paper eq 6-7. A relative vector
// X_r = X_ob - X (eq 1) in Cartesian (x_r, y_r, z_r) or spherical
// (r, theta = azimuth, phi = elevation) coordinates. Templated on the scalar
// so Ceres Jets can differentiate through them.

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace avoidlab {

template <class T>
using Vector3 = Eigen::Matrix<T, 3, 1>;

// Wraps an angle to (-pi, pi].
inline double WrapAngle(double angle) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (angle > -kPi && angle <= kPi) return angle;  // exact when in range
  double wrapped = std::fmod(angle + kPi, kTwoPi);
  if (wrapped <= 0.0) wrapped += kTwoPi;
  return wrapped - kPi;
}

// eq 6: (x, y, z) -> (r, theta, phi).
template <class T>
Vector3<T> CartesianToSpherical(const Vector3<T>& c) {
  using std::atan2;
  using std::sqrt;
  const T horizontal = sqrt(c.x() * c.x() + c.y() * c.y());
  return Vector3<T>(sqrt(c.x() * c.x() + c.y() * c.y() + c.z() * c.z()),
                    atan2(c.y(), c.x()), atan2(c.z(), horizontal));
}

// eq 7: (r, theta, phi) -> (x, y, z).
template <class T>
Vector3<T> SphericalToCartesian(const Vector3<T>& s) {
  using std::cos;
  using std::sin;
  const T r = s(0), theta = s(1), phi = s(2);
  return Vector3<T>(r * cos(theta) * cos(phi), r * sin(theta) * cos(phi),
                    r * sin(phi));
}

// J = d(eq 7)/d(r, theta, phi) at s = (r, theta, phi): maps a spherical
// covariance into Cartesian coordinates (J P J^T).
inline Eigen::Matrix3d SphericalToCartesianJacobian(const Eigen::Vector3d& s) {
  const double r = s(0);
  const double st = std::sin(s(1)), ct = std::cos(s(1));
  const double sp = std::sin(s(2)), cp = std::cos(s(2));
  Eigen::Matrix3d J;
  J << ct * cp, -r * st * cp, -r * ct * sp,  //
      st * cp, r * ct * cp, -r * st * sp,    //
      sp, 0.0, r * cp;
  return J;
}

}  // namespace avoidlab
