#pragma once

// The spherical relative-motion model, written once (paper eq 8-11) and
// templated so Ceres Jets can differentiate it. State x = (r, theta, phi) of
// X_r = X_ob - X in F_U (eq 4); v_rel = (u_r, v_r, w_r) = -V (eq 2).

#include <Eigen/Core>
#include <cmath>

#include "avoidlab/plant/spherical.h"

namespace avoidlab {

// eq 11: x' = f(x, v_rel).
template <class T>
Vector3<T> SphericalDynamics(const Vector3<T>& x, const Vector3<T>& v_rel) {
  using std::cos;
  using std::sin;
  const T r = x(0);
  const T st = sin(x(1)), ct = cos(x(1));
  const T sp = sin(x(2)), cp = cos(x(2));
  const T ur = v_rel(0), vr = v_rel(1), wr = v_rel(2);
  return Vector3<T>(ur * ct * cp + vr * st * cp + wr * sp,          // eq 8
                    (-st * ur + ct * vr) / (r * cp),                // eq 9
                    (-ct * sp * ur - st * sp * vr + cp * wr) / r);  // eq 10
}

// A = df/dx of eq 11 (docs/NOTES.md §5), used by eq 23.
Eigen::Matrix3d SphericalDynamicsJacobian(const Eigen::Vector3d& x,
                                          const Eigen::Vector3d& v_rel);

}  // namespace avoidlab
