#include "avoidlab/estimators/discrete_propagator.h"

#include <cmath>

#include "avoidlab/estimators/spherical_model.h"
#include "avoidlab/plant/spherical.h"

namespace avoidlab {

namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// expm by scaling and squaring of a degree-8 Taylor polynomial; with the
// scaled infinity norm below 1/8 the truncation error is below 4e-14.
Matrix6d Expm(const Matrix6d& M) {
  const double norm = M.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  double scale = 1.0;
  while (norm * scale > 0.125 && squarings < 64) {
    scale *= 0.5;
    ++squarings;
  }
  const Matrix6d X = M * scale;
  Matrix6d term = Matrix6d::Identity();
  Matrix6d E = Matrix6d::Identity();
  for (int k = 1; k <= 8; ++k) {
    term = (term * X / k).eval();
    E += term;
  }
  for (int i = 0; i < squarings; ++i) E = (E * E).eval();
  return E;
}

// Spherical state of the relative vector c, with the azimuth kept
// continuous with `near` (the EKF wraps it afterwards).
Eigen::Vector3d SphericalNear(const Eigen::Vector3d& c,
                              const Eigen::Vector3d& near) {
  Eigen::Vector3d s = CartesianToSpherical<double>(c);
  s(1) = near(1) + WrapAngle(s(1) - near(1));
  return s;
}

}  // namespace

Status DiscretePropagator::Propagate(const UavMotion& motion,
                                     const Eigen::Matrix3d& Q_c,
                                     Eigen::Vector3d& x, Eigen::Matrix3d& P) {
  const double dt = motion.dt;
  if (!(dt >= 0.0) || !std::isfinite(dt)) {
    return Status::Error(FailureCode::kPropagator,
                         "discrete: invalid interval dt");
  }
  if (!x.allFinite())
    return Status::Error(FailureCode::kPropagator,
                         "discrete: non-finite state");
  if (!P.allFinite())
    return Status::Error(FailureCode::kPropagator,
                         "discrete: non-finite covariance");
  if (!InModelDomain(coordinates_, x))
    return Status::Error(FailureCode::kPropagator,
                         "discrete: non-positive range");
  if (dt == 0.0) {
    P = 0.5 * (P + P.transpose()).eval();
    return Status::Ok();
  }
  // eq 1-2: the relative vector moves by minus the UAV's displacement.
  const Eigen::Vector3d& V0 = motion.start.velocity;
  const Eigen::Vector3d& acc = motion.acceleration;
  auto displacement = [&](double tau) -> Eigen::Vector3d {
    return V0 * tau + 0.5 * acc * tau * tau;
  };
  const Eigen::Vector3d s0 = ToSpherical(coordinates_, x);
  const Eigen::Vector3d c0 = SphericalToCartesian<double>(s0);
  const Eigen::Vector3d x_mid = FromSpherical(
      coordinates_, SphericalNear(c0 - displacement(0.5 * dt), s0));
  const Eigen::Vector3d x_end =
      FromSpherical(coordinates_, SphericalNear(c0 - displacement(dt), s0));
  if (!InModelDomain(coordinates_, x_end) ||
      !InModelDomain(coordinates_, x_mid)) {
    return Status::Error(FailureCode::kPropagator,
                         "discrete: range became non-positive");
  }
  // A of eq 23 frozen at the midpoint, v_rel = -V (eq 2).
  const Eigen::Matrix3d A = RelativeDynamicsJacobian(
      coordinates_, x_mid, -motion.VelocityAt(0.5 * dt));
  Eigen::Matrix3d Phi, Q_d;
  if (scheme_ == DiscreteScheme::kVanLoan) {
    // Van Loan: expm([-A Q; 0 A^T] dt) = [. G12; 0 G22], Phi = G22^T,
    // Q_d = Phi G12.
    Matrix6d M = Matrix6d::Zero();
    M.topLeftCorner<3, 3>() = -A * dt;
    M.topRightCorner<3, 3>() = Q_c * dt;
    M.bottomRightCorner<3, 3>() = A.transpose() * dt;
    const Matrix6d G = Expm(M);
    Phi = G.bottomRightCorner<3, 3>().transpose();
    Q_d = Phi * G.topRightCorner<3, 3>();
  } else {
    Phi = Eigen::Matrix3d::Identity() + A * dt;
    Q_d = Q_c * dt;
  }
  Eigen::Matrix3d P_end = Phi * P * Phi.transpose() + Q_d;
  P_end = 0.5 * (P_end + P_end.transpose()).eval();
  if (!P_end.allFinite()) {
    return Status::Error(FailureCode::kPropagator,
                         "discrete: non-finite covariance");
  }
  x = x_end;
  P = P_end;
  return Status::Ok();
}

}  // namespace avoidlab
