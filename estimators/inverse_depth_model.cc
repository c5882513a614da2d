#include "avoidlab/estimators/inverse_depth_model.h"

namespace avoidlab {

Eigen::Matrix3d InverseDepthDynamicsJacobian(const Eigen::Vector3d& x,
                                             const Eigen::Vector3d& v_rel) {
  const double st = std::sin(x(0)), ct = std::cos(x(0));
  const double sp = std::sin(x(1)), cp = std::cos(x(1));
  const double rho = x(2);
  const double ur = v_rel(0), vr = v_rel(1), wr = v_rel(2);
  const double g1 = ur * ct * cp + vr * st * cp + wr * sp;
  const double g2 = (-st * ur + ct * vr) / cp;
  const double g3 = -ct * sp * ur - st * sp * vr + cp * wr;
  Eigen::Matrix3d A;
  // theta' = rho g2
  A(0, 0) = rho * (-ct * ur - st * vr) / cp;
  A(0, 1) = rho * g2 * sp / cp;  // d(1/cp)/dphi = tan(phi) / cp
  A(0, 2) = g2;
  // phi' = rho g3
  A(1, 0) = rho * (st * sp * ur - ct * sp * vr);
  A(1, 1) = rho * (-ct * cp * ur - st * cp * vr - sp * wr);
  A(1, 2) = g3;
  // rho' = -rho^2 g1
  const double rho2 = rho * rho;
  A(2, 0) = -rho2 * (-ur * st * cp + vr * ct * cp);
  A(2, 1) = -rho2 * (-ur * ct * sp - vr * st * sp + wr * cp);
  A(2, 2) = -2.0 * rho * g1;
  return A;
}

}  // namespace avoidlab
