#pragma once

// The coordinates in which a bearing-aligned estimator carries the object
// relative to the UAV, and everything that depends on the choice, written
// once for the propagators and the EKFs (docs/estimators.md):
//   kSpherical:    x = (r, theta, phi), the paper's state (eq 4-11);
//   kInverseDepth: x = (theta, phi, rho) with rho = 1/r, the modified
//                  spherical coordinates of Aidala & Hammel (1983) in the
//                  inverse-depth form of Civera, Davison & Montiel (2008).
// Both share the bearing (theta, phi); only the depth coordinate differs.

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "avoidlab/estimators/inverse_depth_model.h"
#include "avoidlab/estimators/spherical_model.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

enum class RelativeCoordinates { kSpherical = 0, kInverseDepth = 1 };

// Where the azimuth, elevation and depth (r or rho) sit in x.
struct CoordinateLayout {
  int azimuth;
  int elevation;
  int depth;
};

constexpr CoordinateLayout LayoutOf(RelativeCoordinates c) {
  return c == RelativeCoordinates::kSpherical ? CoordinateLayout{1, 2, 0}
                                              : CoordinateLayout{0, 1, 2};
}

// Which components of x are angles (their differences wrap).
constexpr std::array<bool, 3> AngleComponents(RelativeCoordinates c) {
  return c == RelativeCoordinates::kSpherical
             ? std::array<bool, 3>{false, true, false}
             : std::array<bool, 3>{true, false, false};
}

// x' = f(x, v_rel): eq 11, or its inverse-depth form (inverse_depth_model.h).
template <class T>
Vector3<T> RelativeDynamics(RelativeCoordinates c, const Vector3<T>& x,
                            const Vector3<T>& v_rel) {
  return c == RelativeCoordinates::kSpherical
             ? SphericalDynamics<T>(x, v_rel)
             : InverseDepthDynamics<T>(x, v_rel);
}

inline Eigen::Matrix3d RelativeDynamicsJacobian(RelativeCoordinates c,
                                                const Eigen::Vector3d& x,
                                                const Eigen::Vector3d& v_rel) {
  return c == RelativeCoordinates::kSpherical
             ? SphericalDynamicsJacobian(x, v_rel)
             : InverseDepthDynamicsJacobian(x, v_rel);
}

// The model is defined for a positive depth (r > 0, or rho > 0: in front
// of the camera and not at infinity) and finite values.
inline bool InModelDomain(RelativeCoordinates c, const Eigen::Vector3d& x) {
  return x.allFinite() && x(LayoutOf(c).depth) > 0.0;
}

// (r, theta, phi) of x.
inline Eigen::Vector3d ToSpherical(RelativeCoordinates c,
                                   const Eigen::Vector3d& x) {
  return c == RelativeCoordinates::kSpherical ? x : InverseDepthToSpherical(x);
}

// x of the spherical state s = (r, theta, phi).
inline Eigen::Vector3d FromSpherical(RelativeCoordinates c,
                                     const Eigen::Vector3d& s) {
  return c == RelativeCoordinates::kSpherical ? s : SphericalToInverseDepth(s);
}

// d x / d(r, theta, phi) at the spherical state s: maps a spherical
// covariance into these coordinates to first order (G P G^T).
inline Eigen::Matrix3d FromSphericalJacobian(RelativeCoordinates c,
                                             const Eigen::Vector3d& s) {
  return c == RelativeCoordinates::kSpherical
             ? Eigen::Matrix3d::Identity()
             : SphericalToInverseDepthJacobian(s);
}

}  // namespace avoidlab
