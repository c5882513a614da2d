#include "avoidlab/estimators/spherical_model.h"

#include <cmath>

namespace avoidlab {

// A = df/dx of eq 11 at x = (r, theta, phi), docs/NOTES.md §5, with
// (u_r, v_r, w_r) = v_rel.
Eigen::Matrix3d SphericalDynamicsJacobian(const Eigen::Vector3d& x,
                                          const Eigen::Vector3d& v_rel) {
  const double r = x(0);
  const double st = std::sin(x(1)), ct = std::cos(x(1));
  const double sp = std::sin(x(2)), cp = std::cos(x(2));
  const double ur = v_rel(0), vr = v_rel(1), wr = v_rel(2);
  // Rows 2 and 3 of eq 11 (eq 9, eq 10).
  const double f2 = (-st * ur + ct * vr) / (r * cp);
  const double f3 = (-ct * sp * ur - st * sp * vr + cp * wr) / r;

  Eigen::Matrix3d A;
  A(0, 0) = 0.0;
  A(0, 1) = -ur * st * cp + vr * ct * cp;
  A(0, 2) = -ur * ct * sp - vr * st * sp + wr * cp;
  A(1, 0) = -f2 / r;
  A(1, 1) = (-ur * ct - vr * st) / (r * cp);
  A(1, 2) = f2 * sp / cp;  // f2 tan(phi)
  A(2, 0) = -f3 / r;
  A(2, 1) = (ur * st * sp - vr * ct * sp) / r;
  A(2, 2) = (-ur * ct * cp - vr * st * cp - wr * sp) / r;
  return A;
}

}  // namespace avoidlab
