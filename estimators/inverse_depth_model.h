#pragma once

// The relative-motion model in inverse-depth (modified spherical)
// coordinates x = (theta, phi, rho), rho = 1/r: Aidala & Hammel (1983)
// modified polar coordinates, Civera, Davison & Montiel (2008) inverse
// depth. Substituting r = 1/rho into eq 8-10 (docs/estimators.md):
//   theta' =  rho g2,  phi' = rho g3,  rho' = -rho^2 g1,
// with g1 = u_r ct cp + v_r st cp + w_r sp            (eq 8 is r' = g1),
//      g2 = (-st u_r + ct v_r) / cp                   (eq 9 is g2 / r),
//      g3 = -ct sp u_r - st sp v_r + cp w_r           (eq 10 is g3 / r).
// The right-hand side is polynomial in rho: no division by the depth, and
// an object "at infinity" (rho = 0) is a fixed point of the bearing.

#include <Eigen/Core>
#include <cmath>

#include "avoidlab/plant/spherical.h"

namespace avoidlab {

template <class T>
Vector3<T> InverseDepthDynamics(const Vector3<T>& x, const Vector3<T>& v_rel) {
  using std::cos;
  using std::sin;
  const T st = sin(x(0)), ct = cos(x(0));
  const T sp = sin(x(1)), cp = cos(x(1));
  const T rho = x(2);
  const T ur = v_rel(0), vr = v_rel(1), wr = v_rel(2);
  const T g1 = ur * ct * cp + vr * st * cp + wr * sp;
  const T g2 = (-st * ur + ct * vr) / cp;
  const T g3 = -ct * sp * ur - st * sp * vr + cp * wr;
  return Vector3<T>(rho * g2, rho * g3, -rho * rho * g1);
}

// df/dx of InverseDepthDynamics, written out (the tests check it against
// central differences).
Eigen::Matrix3d InverseDepthDynamicsJacobian(const Eigen::Vector3d& x,
                                             const Eigen::Vector3d& v_rel);

// (theta, phi, rho) -> (r, theta, phi) and back.
inline Eigen::Vector3d InverseDepthToSpherical(const Eigen::Vector3d& x) {
  return {1.0 / x(2), x(0), x(1)};
}
inline Eigen::Vector3d SphericalToInverseDepth(const Eigen::Vector3d& s) {
  return {s(1), s(2), 1.0 / s(0)};
}

// d(theta, phi, rho) / d(r, theta, phi) at s.
inline Eigen::Matrix3d SphericalToInverseDepthJacobian(
    const Eigen::Vector3d& s) {
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  G(0, 1) = 1.0;
  G(1, 2) = 1.0;
  G(2, 0) = -1.0 / (s(0) * s(0));
  return G;
}

// d(r, theta, phi) / d(theta, phi, rho) at x.
inline Eigen::Matrix3d InverseDepthToSphericalJacobian(
    const Eigen::Vector3d& x) {
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();
  G(0, 2) = -1.0 / (x(2) * x(2));
  G(1, 0) = 1.0;
  G(2, 1) = 1.0;
  return G;
}

}  // namespace avoidlab
