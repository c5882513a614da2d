#include "estimators/registry.h"

#include <array>

#include "estimators/batch_smoother.h"
#include "estimators/cartesian_ekf.h"
#include "estimators/relative_ekf.h"
#include "estimators/unscented_kf.h"

namespace avoidlab {

std::span<const EstimatorInfo> RegisteredEstimators() {
  static constexpr std::array<EstimatorInfo, 8> kInfo = {{
      {EstimatorKind::kSphericalEkf, "spherical_ekf",
       "The paper's EKF on (r, theta, phi) relative to the UAV (eq 18-30); "
       "propagator rk4 | cvode | discrete",
       "estimator.cvode"},
      {EstimatorKind::kCartesianEkf, "cartesian_ekf",
       "EKF on the obstacle's Cartesian position (inertial or relative to "
       "the UAV) with the bearing measurement and its analytic Jacobian",
       "estimator.cartesian"},
      {EstimatorKind::kBatchSmoother, "batch_smoother",
       "Nonlinear least squares (Ceres) on the inertial position from the "
       "stored bearings, sliding window with marginal prior",
       "estimator.smoother"},
      {EstimatorKind::kInverseDepthEkf, "inverse_depth_ekf",
       "EKF on (theta, phi, rho = 1/r) relative to the UAV: modified "
       "spherical / inverse-depth coordinates, eq 19 prior and Q mapped; "
       "propagator rk4 | cvode | discrete",
       "estimator.cvode"},
      {EstimatorKind::kIteratedEkf, "iterated_ekf",
       "The spherical EKF with Gauss-Newton iterations in the measurement "
       "update (R_k re-evaluated at each iterate); propagator rk4 | cvode | "
       "discrete",
       "estimator.iterated"},
      {EstimatorKind::kSphericalUkf, "ukf_spherical",
       "Unscented Kalman filter on (r, theta, phi) relative to the UAV: "
       "sigma points through eq 11 (RK4), angle-aware means, eq 30 Q",
       "estimator.ukf"},
      {EstimatorKind::kInverseDepthUkf, "ukf_inverse_depth",
       "Unscented Kalman filter on (theta, phi, rho = 1/r) relative to the "
       "UAV: sigma points through the inverse-depth dynamics (RK4)",
       "estimator.ukf"},
      {EstimatorKind::kCartesianUkf, "ukf_cartesian",
       "Unscented Kalman filter on the Cartesian position (frame and "
       "q_position of estimator.cartesian) with the bearing measurement "
       "through the sigma points",
       "estimator.ukf"},
  }};
  return kInfo;
}

std::unique_ptr<Estimator> MakeEstimator(EstimatorKind kind,
                                         const EstimatorOptions& options) {
  switch (kind) {
    case EstimatorKind::kSphericalEkf:
      return std::make_unique<SphericalEkf>(options);
    case EstimatorKind::kCartesianEkf:
      return std::make_unique<CartesianEkf>(options);
    case EstimatorKind::kBatchSmoother:
      return std::make_unique<BatchSmoother>(options);
    case EstimatorKind::kInverseDepthEkf:
      return std::make_unique<InverseDepthEkf>(options);
    case EstimatorKind::kIteratedEkf:
      return std::make_unique<IteratedEkf>(options);
    case EstimatorKind::kSphericalUkf:
      return std::make_unique<SphericalUkf>(options);
    case EstimatorKind::kInverseDepthUkf:
      return std::make_unique<InverseDepthUkf>(options);
    case EstimatorKind::kCartesianUkf:
      return std::make_unique<CartesianUkf>(options);
  }
  return nullptr;
}

}  // namespace avoidlab
