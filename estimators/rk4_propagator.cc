#include "estimators/rk4_propagator.h"

namespace avoidlab {

namespace {

// Right-hand side of the joint system: x' = f(x, v_rel) (eq 22) and
// P' = A P + P A^T + Q_c (eq 23).
void JointDerivative(RelativeCoordinates c, const Eigen::Vector3d& x,
                     const Eigen::Matrix3d& P, const Eigen::Vector3d& v_rel,
                     const Eigen::Matrix3d& Q_c, Eigen::Vector3d& x_dot,
                     Eigen::Matrix3d& P_dot) {
  x_dot = RelativeDynamics<double>(c, x, v_rel);
  const Eigen::Matrix3d A = RelativeDynamicsJacobian(c, x, v_rel);
  P_dot.noalias() = A * P;
  P_dot += P_dot.transpose().eval() + Q_c;
}

}  // namespace

Status Rk4Propagator::Propagate(const UavMotion& motion,
                                const Eigen::Matrix3d& Q_c, Eigen::Vector3d& x,
                                Eigen::Matrix3d& P) {
  if (substeps_ < 1)
    return Status::Error(FailureCode::kPropagator,
                         "rk4: substeps must be at least 1");
  const double h = motion.dt / substeps_;
  Eigen::Vector3d k1x, k2x, k3x, k4x;
  Eigen::Matrix3d k1P, k2P, k3P, k4P;
  for (int i = 0; i < substeps_; ++i) {
    const double tau = i * h;
    // v_rel(tau) = -V(tau) (eq 2), sampled at the RK4 nodes.
    const Eigen::Vector3d v0 = -motion.VelocityAt(tau);
    const Eigen::Vector3d v_half = -motion.VelocityAt(tau + 0.5 * h);
    const Eigen::Vector3d v1 = -motion.VelocityAt(tau + h);
    JointDerivative(coordinates_, x, P, v0, Q_c, k1x, k1P);
    JointDerivative(coordinates_, x + 0.5 * h * k1x, P + 0.5 * h * k1P, v_half,
                    Q_c, k2x, k2P);
    JointDerivative(coordinates_, x + 0.5 * h * k2x, P + 0.5 * h * k2P, v_half,
                    Q_c, k3x, k3P);
    JointDerivative(coordinates_, x + h * k3x, P + h * k3P, v1, Q_c, k4x, k4P);
    x += (h / 6.0) * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
    P += (h / 6.0) * (k1P + 2.0 * k2P + 2.0 * k3P + k4P);
    if (!x.allFinite())
      return Status::Error(FailureCode::kPropagator, "rk4: non-finite state");
    if (!P.allFinite())
      return Status::Error(FailureCode::kPropagator,
                           "rk4: non-finite covariance");
    if (!InModelDomain(coordinates_, x))
      return Status::Error(FailureCode::kPropagator,
                           coordinates_ == RelativeCoordinates::kSpherical
                               ? "rk4: range became non-positive"
                               : "rk4: inverse depth became non-positive");
  }
  P = 0.5 * (P + P.transpose()).eval();
  return Status::Ok();
}

}  // namespace avoidlab
