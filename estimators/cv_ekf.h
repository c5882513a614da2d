#pragma once

// The constant-velocity EKF (docs/estimators.md, Constant-velocity EKF): an
// EKF on the object's inertial position and velocity x = [p; v], built
// from the two models apart from it -- the motion model (motion_model.h:
// constant or nearly constant velocity) and the bearing model
// (bearing_model.h: eq 6b-6c, its Jacobian, R of eq 16-17 or a constant
// sigma). The known UAV state enters only the measurement, d = p - X. The
// initial position is the range guess along the first bearing with P0 of
// eq 19 mapped into Cartesian coordinates; the velocity prior is its own
// (moving_object_options.h). Joseph-form update (eq 26).

#include <Eigen/Core>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/motion_model.h"
#include "avoidlab/estimators/moving_object_options.h"

namespace avoidlab {

class CvEkf final : public Estimator {
 public:
  using Vector6 = MotionModel::Vector6;
  using Matrix6 = MotionModel::Matrix6;

  CvEkf(const EstimatorBeliefs& shared, const MovingObjectOptions& options);

  std::string_view name() const override { return "cv_ekf"; }
  EstimatedState state() const override {
    return EstimatedState::kPositionVelocity;
  }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  // Step 5: the position restarts at the point with the eq 19 prior; the
  // velocity restarts at its prior too.
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Eigen::Vector3d InertialPosition(const UavState&) const override {
    return x_.head<3>();
  }
  Eigen::Matrix3d InertialCovariance(const UavState&) const override {
    return P_.topLeftCorner<3, 3>();
  }
  Eigen::Vector3d InertialVelocity(const UavState&) const override {
    return x_.tail<3>();
  }
  Eigen::Matrix<double, 6, 6> InertialStateCovariance(
      const UavState&) const override {
    return P_;
  }
  NativeEstimate Native() const override { return {x_, P_}; }
  Eigen::Vector3d NativeOf(const UavState&,
                           const Eigen::Vector3d& object) const override {
    return object;
  }
  NativeVector NativeOfState(const UavState&, const Eigen::Vector3d& position,
                             const Eigen::Vector3d& velocity) const override;
  const Innovation& LastInnovation() const override { return innovation_; }

  // Sets x and P, for a filter built from these (rp_cv_ekf merges two of
  // its components into one). After Initialize only; P must be positive
  // definite.
  Status SetState(const Vector6& x, const Matrix6& P);

 private:
  Status Start(const UavState& uav, const Eigen::Vector3d& relative);

  EstimatorBeliefs shared_;
  MovingObjectOptions options_;
  MotionModel motion_;
  BearingModel bearing_;
  Innovation innovation_;
  double e_r_ = 0.0;  // e_R of eq 19 [m]
  Vector6 x_ = Vector6::Zero();
  Matrix6 P_ = Matrix6::Zero();
  bool initialized_ = false;
};

}  // namespace avoidlab
