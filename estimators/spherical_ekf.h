#pragma once

// The paper's spherical-coordinate EKF (eq 18-30, Appendix Steps 1-7):
// state (r, theta, phi) of the object relative to the UAV, linear bearing
// measurement C = [0 1 0; 0 0 1], R_k from the filter's own range estimate
// and its own m0, delta (eq 28), P0 by eq 19, Joseph-form update (eq 26).

#include <memory>
#include <numbers>

#include "common/fields.h"
#include "estimators/estimator.h"
#include "estimators/spherical_propagator.h"
#include "plant/process_noise.h"

namespace avoidlab {

// The filter's beliefs. They are the filter's own copies: tuning changes
// these, never the world's camera or process noise.
struct SphericalEkfOptions {
  // Q of eq 30 (range, azimuth, elevation).
  double q_range = 0.2;        // m^2/s (continuous) or m^2 per step
  double q_azimuth = 0.025;    // rad^2/s or rad^2 per step
  double q_elevation = 0.025;  // rad^2/s or rad^2 per step
  NoiseInterpretation q_interpretation = NoiseInterpretation::kContinuous;
  // P0 weights of eq 19 and e_R = e_r_fraction * initial range guess.
  double a1 = 1.0;
  double a2 = 2.0;
  double a3 = 2.0;
  double e_r_fraction = 0.5;
  // The filter's own measurement-noise model for R_k (eq 16-17, 28).
  double m0 = 20.0;
  double delta = 0.99;
  double width_of_view_deg = 120.0;
  // How eq 22-23 are integrated.
  PropagatorKind propagator = PropagatorKind::kRk4;
  int rk4_substeps = 1;
  // A range estimate below this is reported as a numerical failure.
  double min_range = 0.1;

  double width_of_view_rad() const {
    return width_of_view_deg * std::numbers::pi / 180.0;
  }
  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "estimator"); }
};

class SphericalEkf final : public Estimator {
 public:
  explicit SphericalEkf(const SphericalEkfOptions& options);
  SphericalEkf(const SphericalEkfOptions& options,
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
  NativeEstimate Native() const override { return {x_, P_}; }

  // P0 of eq 19 for the current e_R.
  Eigen::Matrix3d InitialCovariance() const;
  // R_k of eq 28 at range estimate r.
  Eigen::Matrix2d MeasurementCovariance(double range) const;

 private:
  SphericalEkfOptions options_;
  std::unique_ptr<SphericalPropagator> propagator_;
  Eigen::Matrix3d Q_c_;  // continuous-time Q used by eq 23
  double e_r_ = 0.0;     // e_R of eq 19 [m]
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  bool initialized_ = false;  // Initialize has succeeded
};

}  // namespace avoidlab
