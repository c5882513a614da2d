#pragma once

// What every Gaussian filter of a moving object shares (docs/estimators.md,
// Models apart from filters): the state x = [p; v] with its covariance P,
// the start (the range guess along the first bearing, eq 19 mapped on the
// position, the velocity prior of moving_object_prior.h), the prediction by
// the motion model (linear: F x, F P F^T + Q exactly), the Step 5 restart,
// and the checks around an update. A filter supplies its measurement
// update only (Correct): the EKF's (cv_ekf.h) or the unscented one
// (cv_ukf.h).

#include <Eigen/Core>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/motion_model.h"
#include "avoidlab/estimators/moving_object_options.h"

namespace avoidlab {

class GaussianMovingFilter : public Estimator {
 public:
  using Vector6 = MotionModel::Vector6;
  using Matrix6 = MotionModel::Matrix6;

  EstimatedState state() const override {
    return EstimatedState::kPositionVelocity;
  }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  // Checks the inputs and the result of Correct, and keeps the result.
  Status Update(const UavState& uav, const Bearing& measurement) override;
  // Step 5: the position restarts at the point with the eq 19 prior, the
  // velocity at its prior.
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  // The moving state's Step 5: the position as above, the velocity's prior
  // spread around `velocity`.
  Status ReinitializeState(const UavState& uav, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& velocity) override;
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

 protected:
  GaussianMovingFilter(const EstimatorBeliefs& shared,
                       const MovingObjectOptions& options);

  // The measurement update of (x, P) with the bearing z seen from `uav`,
  // the state's range from it `range` (checked above min_range, its line
  // of sight not vertical); sets innovation_ (applied false). Returns a
  // failure for a non-positive-definite innovation covariance; Update
  // checks the rest.
  virtual Status Correct(const UavState& uav, const Bearing& z, double range,
                         Vector6& x, Matrix6& P) = 0;

  const BearingModel& bearing() const { return bearing_; }
  Innovation innovation_;

 private:
  // The prior of [p; v] at relative = p - X, the velocity's mean at
  // `velocity`.
  Status Start(const UavState& uav, const Eigen::Vector3d& relative,
               const Eigen::Vector3d& velocity);

  EstimatorBeliefs shared_;
  MovingObjectOptions options_;
  MotionModel motion_;
  BearingModel bearing_;
  double e_r_ = 0.0;  // e_R of eq 19 [m]
  Vector6 x_ = Vector6::Zero();
  Matrix6 P_ = Matrix6::Zero();
  bool initialized_ = false;
};

}  // namespace avoidlab
