#pragma once

// Analytic Jacobian of the bearing measurement BearingOf (plant/bearing.h,
// eq 6b-6c) with respect to the Cartesian relative vector d = X_ob - X.
// Since X is known, it is also the Jacobian with respect to the obstacle's
// inertial position X_ob.

#include <Eigen/Core>
#include <cmath>

#include "avoidlab/plant/spherical.h"

namespace avoidlab {

// d(theta, phi)/d(x, y, z) for theta = atan2(y, x),
// phi = atan2(z, sqrt(x^2 + y^2)). With rho^2 = x^2 + y^2, r^2 = rho^2 + z^2:
//   d theta = (-y, x, 0) / rho^2
//   d phi   = (-x z / rho, -y z / rho, rho) / r^2
// Both rows are orthogonal to d (docs/NOTES.md §5): a bearing says nothing
// about the range. Undefined on the vertical axis (rho = 0), where theta is
// undefined; the caller checks rho.
template <class T>
Eigen::Matrix<T, 2, 3> BearingJacobian(const Vector3<T>& d) {
  using std::sqrt;
  const T rho2 = d.x() * d.x() + d.y() * d.y();
  const T rho = sqrt(rho2);
  const T r2 = rho2 + d.z() * d.z();
  const T zr = d.z() / (rho * r2);
  Eigen::Matrix<T, 2, 3> H;
  H << -d.y() / rho2, d.x() / rho2, T(0),  //
      -d.x() * zr, -d.y() * zr, rho / r2;
  return H;
}

}  // namespace avoidlab
