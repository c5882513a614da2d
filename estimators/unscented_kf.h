#pragma once

// Unscented Kalman filters (docs/estimators.md) on three parametrisations of
// one stationary object, each with the beliefs of the EKF of the same
// coordinates:
//   ukf_spherical     (r, theta, phi) relative to the UAV, Q of eq 30;
//   ukf_inverse_depth (theta, phi, rho = 1/r), eq 30's Q mapped;
//   ukf_cartesian     the object's position (estimator.cartesian.frame:
//                     inertial or relative to the UAV), q_position.
// All start from the eq 19 prior mapped into their coordinates and take R_k
// of eq 28 at their own range estimate. The time update sends the sigma
// points through the dynamics (RK4 of eq 11 or its inverse-depth form with
// estimator.rk4_substeps; the Cartesian transition is exact) and adds Q dt
// (or Q once per interval, q_interpretation = discrete); the measurement
// update redraws the sigma points and transforms them through the bearing.
// Angle components are averaged on the circle and their residuals wrapped
// (unscented_transform.h).

#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/cartesian_ekf_options.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/motion_model.h"
#include "avoidlab/estimators/ukf_options.h"
#include "avoidlab/estimators/unscented_transform.h"

namespace avoidlab {

enum class UkfCoordinates { kSpherical = 0, kInverseDepth = 1, kCartesian = 2 };

template <UkfCoordinates C>
class UnscentedKf final : public Estimator {
 public:
  // `cartesian` (frame, q_position) is read by the Cartesian filter only.
  UnscentedKf(const EstimatorBeliefs& options, const UkfOptions& ukf,
              const CartesianEkfOptions& cartesian = {});

  std::string_view name() const override;
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  NativeEstimate Native() const override { return {x_, P_, kAngles}; }
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  const Innovation& LastInnovation() const override { return innovation_; }

  // R_k of eq 28 at range estimate r.
  Eigen::Matrix2d MeasurementCovariance(double range) const;
  // The bearing-model prediction of one state seen from `uav_position`.
  Eigen::Vector2d MeasurementOf(const Eigen::Vector3d& x,
                                const Eigen::Vector3d& uav_position) const;
  const UnscentedWeights& weights() const { return weights_; }

 private:
  static constexpr std::array<bool, 3> kAngles =
      C == UkfCoordinates::kSpherical      ? std::array{false, true, false}
      : C == UkfCoordinates::kInverseDepth ? std::array{true, false, false}
                                           : std::array{false, false, false};

  // X_ob - X of state x for a UAV at `uav_position`, and back.
  Eigen::Vector3d RelativeOf(const Eigen::Vector3d& x,
                             const Eigen::Vector3d& uav_position) const;
  Eigen::Vector3d StateOf(const Eigen::Vector3d& relative,
                          const Eigen::Vector3d& uav_position) const;
  // G M G^T, G = d x / d(r, theta, phi) at the relative vector `relative`:
  // a spherical covariance (eq 19 P0, eq 30 Q) in these coordinates.
  Eigen::Matrix3d FromSphericalCovariance(
      const Eigen::Matrix3d& M, const Eigen::Vector3d& relative) const;
  // The process-noise covariance added over one interval of length dt.
  Eigen::Matrix3d ProcessNoise(const Eigen::Vector3d& relative,
                               double dt) const;
  // One sigma point through the dynamics over the interval.
  Status Transition(const UavMotion& motion, Eigen::Vector3d& x) const;
  Status CheckState(const Eigen::Vector3d& x,
                    const Eigen::Vector3d& uav_position,
                    std::string_view when) const;
  void WrapAngles(Eigen::Vector3d& x) const;

  EstimatorBeliefs options_;
  CartesianEkfOptions cartesian_;
  UnscentedWeights weights_;
  StaticMotionModel static_motion_;  // Cartesian: q_position
  BearingModel bearing_;             // eq 16-17, 28
  bool relative_frame_ = true;       // Cartesian: X_ob - X rather than X_ob
  double e_r_ = 0.0;                 // e_R of eq 19 [m]
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  bool initialized_ = false;  // Initialize has succeeded
  Innovation innovation_;
};

using SphericalUkf = UnscentedKf<UkfCoordinates::kSpherical>;
using InverseDepthUkf = UnscentedKf<UkfCoordinates::kInverseDepth>;
using CartesianUkf = UnscentedKf<UkfCoordinates::kCartesian>;

extern template class UnscentedKf<UkfCoordinates::kSpherical>;
extern template class UnscentedKf<UkfCoordinates::kInverseDepth>;
extern template class UnscentedKf<UkfCoordinates::kCartesian>;

}  // namespace avoidlab
