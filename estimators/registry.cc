#include "estimators/registry.h"

#include <array>

#include "estimators/spherical_ekf.h"

namespace avoidlab {

std::span<const EstimatorInfo> RegisteredEstimators() {
  static constexpr std::array<EstimatorInfo, 1> kInfo = {{
      {EstimatorKind::kSphericalEkf, "spherical_ekf",
       "The paper's EKF on (r, theta, phi) relative to the UAV (eq 18-30); "
       "propagator rk4 | cvode | discrete",
       "estimator.cvode"},
  }};
  return kInfo;
}

std::unique_ptr<Estimator> MakeEstimator(EstimatorKind kind,
                                         const EstimatorOptions& options) {
  switch (kind) {
    case EstimatorKind::kSphericalEkf:
      return std::make_unique<SphericalEkf>(options);
    case EstimatorKind::kCartesianEkf:
    case EstimatorKind::kBatchSmoother:
      return nullptr;  // not built yet
  }
  return nullptr;
}

}  // namespace avoidlab
