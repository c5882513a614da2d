#pragma once

// The paper's spherical-coordinate EKF (eq 18-30, Appendix Steps 1-7):
// state (r, theta, phi) of the object relative to the UAV, linear bearing
// measurement C = [0 1 0; 0 0 1], R_k from the filter's own range estimate
// and its own m0, delta (eq 28), P0 by eq 19, Joseph-form update (eq 26).

#include <memory>
#include <numbers>

#include "estimators/estimator.h"
#include "estimators/estimator_options.h"
#include "estimators/spherical_propagator.h"

namespace avoidlab {

class SphericalEkf final : public Estimator {
 public:
  explicit SphericalEkf(const EstimatorOptions& options);
  SphericalEkf(const EstimatorOptions& options,
               std::unique_ptr<SphericalPropagator> propagator);

  std::string_view name() const override { return "spherical_ekf"; }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  NativeEstimate Native() const override {
    return {x_, P_, {false, true, false}};
  }
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  const Innovation& LastInnovation() const override { return innovation_; }

  // P0 of eq 19 for the current e_R.
  Eigen::Matrix3d InitialCovariance() const;
  // R_k of eq 28 at range estimate r.
  Eigen::Matrix2d MeasurementCovariance(double range) const;

 private:
  EstimatorOptions options_;
  std::unique_ptr<SphericalPropagator> propagator_;
  Eigen::Matrix3d Q_c_;  // continuous-time Q used by eq 23
  double e_r_ = 0.0;     // e_R of eq 19 [m]
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  bool initialized_ = false;  // Initialize has succeeded
  Innovation innovation_;
};

}  // namespace avoidlab
