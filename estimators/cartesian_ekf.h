#pragma once

// A Cartesian EKF for one stationary object (issue 3, section 2). State: the
// object's inertial position X_ob (static) or its position relative to the
// UAV X_ob - X (moved by the known UAV velocity), option
// estimator.cartesian.frame. Measurement: the bearing of X_ob - X
// (BearingOf, eq 6b-6c) with the analytic Jacobian of bearing_jacobian.h.
// Same beliefs as the spherical EKF: the first bearing and the range guess
// for the initial state, P0 of eq 19 mapped into Cartesian coordinates, R_k
// of eq 28 at the filter's own range estimate, Joseph-form update (eq 26).

#include <Eigen/Core>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/cartesian_ekf_options.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/motion_model.h"

namespace avoidlab {

class CartesianEkf final : public Estimator {
 public:
  CartesianEkf(const EstimatorBeliefs& options,
               const CartesianEkfOptions& cartesian);

  std::string_view name() const override { return "cartesian_ekf"; }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  // x in the option's frame (inertial X_ob or relative X_ob - X) and its P.
  NativeEstimate Native() const override { return {x_, P_}; }
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  const Innovation& LastInnovation() const override { return innovation_; }

  // P0 of eq 19 (with the e_R of Initialize) mapped into Cartesian
  // coordinates at the relative vector `relative`: J P0 J^T with
  // J = d(eq 7)/d(r, theta, phi).
  Eigen::Matrix3d InitialCovariance(const Eigen::Vector3d& relative) const;
  // R_k of eq 28 at range estimate r.
  Eigen::Matrix2d MeasurementCovariance(double range) const;
  // Sets the state x (in the option's frame) and its covariance P, for a
  // filter built from these (rp_ekf merges two of its components into
  // one). After Initialize only; P must be positive definite. The e_R of
  // Initialize and the last innovation are kept.
  Status SetState(const Eigen::Vector3d& x, const Eigen::Matrix3d& P);

 private:
  // InitialCovariance for a given e_R.
  Eigen::Matrix3d MappedPrior(const Eigen::Vector3d& relative,
                              double e_r) const;
  // X_ob - X for a UAV at `uav_position` from the state x.
  Eigen::Vector3d RelativeOf(const Eigen::Vector3d& x,
                             const Eigen::Vector3d& uav_position) const;

  EstimatorBeliefs options_;
  CartesianEkfOptions cartesian_;
  // The object stands still up to q_position (the motion-model seam), seen
  // by the paper's bearing model.
  StaticMotionModel motion_;
  BearingModel bearing_;
  Innovation innovation_;
  bool relative_frame_ = false;  // cartesian_.frame == kRelative
  double e_r_ = 0.0;             // e_R of eq 19 [m]
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  bool initialized_ = false;  // Initialize has succeeded
};

}  // namespace avoidlab
