#include "avoidlab/estimators/rk4_propagator.h"

#include <Eigen/Cholesky>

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

void Rk4Propagator::TransitionStep(const Eigen::Vector3d& v0,
                                   const Eigen::Vector3d& v_half,
                                   const Eigen::Vector3d& v1, double h,
                                   const Eigen::Matrix3d& Q_c,
                                   Eigen::Vector3d& x,
                                   Eigen::Matrix3d& P) const {
  const RelativeCoordinates c = coordinates_;
  // The same stages for x as the joint form; A at each stage's state.
  const Eigen::Vector3d k1 = RelativeDynamics<double>(c, x, v0);
  const Eigen::Vector3d x2 = x + 0.5 * h * k1;
  const Eigen::Vector3d k2 = RelativeDynamics<double>(c, x2, v_half);
  const Eigen::Vector3d x3 = x + 0.5 * h * k2;
  const Eigen::Vector3d k3 = RelativeDynamics<double>(c, x3, v_half);
  const Eigen::Vector3d x4 = x + h * k3;
  const Eigen::Vector3d k4 = RelativeDynamics<double>(c, x4, v1);
  const Eigen::Matrix3d A1 = RelativeDynamicsJacobian(c, x, v0);
  const Eigen::Matrix3d A2 = RelativeDynamicsJacobian(c, x2, v_half);
  const Eigen::Matrix3d A3 = RelativeDynamicsJacobian(c, x3, v_half);
  const Eigen::Matrix3d A4 = RelativeDynamicsJacobian(c, x4, v1);
  // Phi' = A Phi from Phi(0) = I.
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d K1 = A1;
  const Eigen::Matrix3d K2 = A2 * (I + 0.5 * h * K1);
  const Eigen::Matrix3d K3 = A3 * (I + 0.5 * h * K2);
  const Eigen::Matrix3d K4 = A4 * (I + h * K3);
  const Eigen::Matrix3d Phi = I + (h / 6.0) * (K1 + 2.0 * K2 + 2.0 * K3 + K4);
  // Q_d = int_0^h Phi(h, s) Q Phi(h, s)^T ds: RK4 on S' = A S + S A^T + Q
  // from S(0) = 0 with the same stages (to first order h Q, positive
  // semi-definite for a positive semi-definite Q).
  auto lyapunov = [&Q_c](const Eigen::Matrix3d& A, const Eigen::Matrix3d& S) {
    const Eigen::Matrix3d AS = A * S;
    return Eigen::Matrix3d(AS + AS.transpose() + Q_c);
  };
  const Eigen::Matrix3d L1 = lyapunov(A1, Eigen::Matrix3d::Zero());
  const Eigen::Matrix3d L2 = lyapunov(A2, 0.5 * h * L1);
  const Eigen::Matrix3d L3 = lyapunov(A3, 0.5 * h * L2);
  const Eigen::Matrix3d L4 = lyapunov(A4, h * L3);
  Eigen::Matrix3d Q_d = (h / 6.0) * (L1 + 2.0 * L2 + 2.0 * L3 + L4);
  Q_d = 0.5 * (Q_d + Q_d.transpose()).eval();
  // Where h |A| is large (a few metres from the object) that S can lose
  // definiteness; then Q_d is Simpson's rule on Phi(h, s) Q Phi(h, s)^T
  // (positive weights, so positive semi-definite), with Phi(h, h/2) to
  // second order at the midpoint: less accurate, never indefinite.
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(Q_d);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() >= 0.0)) {
    const Eigen::Matrix3d A_mid = 0.5 * (A2 + A3);
    const Eigen::Matrix3d Phi_half =
        I + 0.5 * h * A_mid + (0.125 * h * h) * (A_mid * A_mid);
    Q_d = (h / 6.0) * (Phi * Q_c * Phi.transpose() +
                       4.0 * Phi_half * Q_c * Phi_half.transpose() + Q_c);
  }
  x += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  P = Phi * P * Phi.transpose() + Q_d;
}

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
    if (covariance_ == Rk4Covariance::kTransition) {
      TransitionStep(v0, v_half, v1, h, Q_c, x, P);
    } else {
      JointDerivative(coordinates_, x, P, v0, Q_c, k1x, k1P);
      JointDerivative(coordinates_, x + 0.5 * h * k1x, P + 0.5 * h * k1P,
                      v_half, Q_c, k2x, k2P);
      JointDerivative(coordinates_, x + 0.5 * h * k2x, P + 0.5 * h * k2P,
                      v_half, Q_c, k3x, k3P);
      JointDerivative(coordinates_, x + h * k3x, P + h * k3P, v1, Q_c, k4x,
                      k4P);
      x += (h / 6.0) * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      P += (h / 6.0) * (k1P + 2.0 * k2P + 2.0 * k3P + k4P);
    }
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
