#pragma once

// NGG (eq 32) and DGG (eq 33) in the XY and XZ planes, the gain schedule of
// docs/NOTES.md §3 and the correlation of eq 34-35. All functions here are
// pure.

#include <Eigen/Core>
#include <array>
#include <string_view>

namespace avoidlab {

enum class GuidanceLawKind { kDgg = 0, kNgg = 1 };
inline constexpr std::array<std::string_view, 2> kGuidanceLawNames = {"dgg",
                                                                      "ngg"};

// Desired lateral speeds v* = u rho_y / rho_x, w* = u rho_z / rho_x for the
// relative aiming vector rho = X_ap - X (Appendix 7.6, docs/NOTES.md §1.3).
Eigen::Vector2d DesiredLateralVelocity(const Eigen::Vector3d& V,
                                       const Eigen::Vector3d& rho);

// Signed angle from V_xy to rho_xy (theta_y) and from V_xz to rho_xz
// (theta_z), docs/NOTES.md §1.2.
Eigen::Vector2d AimingAngles(const Eigen::Vector3d& V,
                             const Eigen::Vector3d& rho);

// eq 33: a = -k (V_lat - V_lat*), with k = (k_v, k_w).
Eigen::Vector2d DggCommand(const Eigen::Vector3d& V, const Eigen::Vector3d& rho,
                           const Eigen::Vector2d& k);

// eq 32: a = k_hat .* sin(theta), with k_hat = (k_hat_v, k_hat_w).
Eigen::Vector2d NggCommand(const Eigen::Vector3d& V, const Eigen::Vector3d& rho,
                           const Eigen::Vector2d& k_hat);

// eq 34-35 solved for k_hat: the NGG gain that makes NGG equal DGG with k.
Eigen::Vector2d CorrelatedNggGain(const Eigen::Vector3d& V,
                                  const Eigen::Vector3d& rho,
                                  const Eigen::Vector2d& k);

// docs/NOTES.md §3 without correlation: k_hat = k * sqrt(u^2 + v^2) (resp. w).
Eigen::Vector2d UncorrelatedNggGain(const Eigen::Vector3d& V,
                                    const Eigen::Vector2d& k);

// docs/NOTES.md §3: k = min(N_g / t_go, k_max) with t_go = rho_x / u.
double ScheduledGain(double rho_x, double u, double n_g, double k_max);

}  // namespace avoidlab
