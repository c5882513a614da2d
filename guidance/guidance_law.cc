#include "avoidlab/guidance/guidance_law.h"

#include <algorithm>
#include <cmath>

namespace avoidlab {

Eigen::Vector2d DesiredLateralVelocity(const Eigen::Vector3d& V,
                                       const Eigen::Vector3d& rho) {
  // Appendix 7.6 with the relative aiming vector (docs/NOTES.md §1.3).
  const double u = V.x();
  return {u * rho.y() / rho.x(), u * rho.z() / rho.x()};
}

Eigen::Vector2d AimingAngles(const Eigen::Vector3d& V,
                             const Eigen::Vector3d& rho) {
  // docs/NOTES.md §1.2: signed angle from (u, v) to (rho_x, rho_y), resp. (u,
  // w) to (rho_x, rho_z).
  const double u = V.x();
  const double v = V.y();
  const double w = V.z();
  return {std::atan2(u * rho.y() - v * rho.x(), u * rho.x() + v * rho.y()),
          std::atan2(u * rho.z() - w * rho.x(), u * rho.x() + w * rho.z())};
}

Eigen::Vector2d DggCommand(const Eigen::Vector3d& V, const Eigen::Vector3d& rho,
                           const Eigen::Vector2d& k) {
  // eq 33 (the stable sign, docs/NOTES.md §1.1).
  const Eigen::Vector2d lateral_star = DesiredLateralVelocity(V, rho);
  return {-k(0) * (V.y() - lateral_star(0)), -k(1) * (V.z() - lateral_star(1))};
}

Eigen::Vector2d NggCommand(const Eigen::Vector3d& V, const Eigen::Vector3d& rho,
                           const Eigen::Vector2d& k_hat) {
  // eq 32.
  const Eigen::Vector2d theta = AimingAngles(V, rho);
  return {k_hat(0) * std::sin(theta(0)), k_hat(1) * std::sin(theta(1))};
}

Eigen::Vector2d CorrelatedNggGain(const Eigen::Vector3d& V,
                                  const Eigen::Vector3d& rho,
                                  const Eigen::Vector2d& k) {
  // eq 34-35: k_v = k_hat_v u / (sqrt(u^2+v^2) sqrt(u^2+v*^2)), solved for
  // k_hat_v (same for w).
  const double u = V.x();
  const Eigen::Vector2d lateral_star = DesiredLateralVelocity(V, rho);
  const double k_hat_v = k(0) * std::hypot(u, V.y()) *
                         std::hypot(u, lateral_star(0)) / std::abs(u);
  const double k_hat_w = k(1) * std::hypot(u, V.z()) *
                         std::hypot(u, lateral_star(1)) / std::abs(u);
  return {k_hat_v, k_hat_w};
}

Eigen::Vector2d UncorrelatedNggGain(const Eigen::Vector3d& V,
                                    const Eigen::Vector2d& k) {
  // docs/NOTES.md §3.
  return {k(0) * std::hypot(V.x(), V.y()), k(1) * std::hypot(V.x(), V.z())};
}

double ScheduledGain(double rho_x, double u, double n_g, double k_max) {
  // docs/NOTES.md §3: k = min(N_g / t_go, k_max), t_go = rho_x / u.
  const double t_go = rho_x / u;
  if (!(t_go > 0.0)) return k_max;
  return std::min(n_g / t_go, k_max);
}

}  // namespace avoidlab
