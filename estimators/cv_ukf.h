#pragma once

// The constant-velocity UKF (docs/estimators.md, Constant-velocity UKF): an
// unscented Kalman filter on the object's inertial position and velocity
// x = [p; v] (6 states, 13 sigma points of the scaled unscented transform,
// unscented_transform.h, [estimator.ukf]), on the two models apart from
// any filter: the motion model (motion_model.h) predicts, and since it is
// linear its prediction is the unscented one exactly, so it is applied in
// closed form; the bearing model (bearing_model.h) is pushed through the
// sigma points in the update. Its prior is that of cv_ekf (eq 19 on the
// position, the velocity prior of [estimator.moving_object]).

#include <Eigen/Core>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/motion_model.h"
#include "avoidlab/estimators/moving_object_options.h"
#include "avoidlab/estimators/ukf_options.h"
#include "avoidlab/estimators/unscented_transform.h"

namespace avoidlab {

class CvUkf final : public Estimator {
 public:
  using Vector6 = MotionModel::Vector6;
  using Matrix6 = MotionModel::Matrix6;

  CvUkf(const EstimatorBeliefs& shared, const UkfOptions& ukf,
        const MovingObjectOptions& model);

  std::string_view name() const override { return "cv_ukf"; }
  EstimatedState state() const override {
    return EstimatedState::kPositionVelocity;
  }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  // Step 5: the position restarts at the point with the eq 19 prior, the
  // velocity at its prior.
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

  static constexpr int kStates = 6;
  static constexpr int kPoints = 2 * kStates + 1;

 private:
  Status Start(const UavState& uav, const Eigen::Vector3d& relative);

  EstimatorBeliefs shared_;
  MovingObjectOptions model_;
  UnscentedWeights weights_;
  MotionModel motion_;
  BearingModel bearing_;
  Innovation innovation_;
  double e_r_ = 0.0;  // e_R of eq 19 [m]
  Vector6 x_ = Vector6::Zero();
  Matrix6 P_ = Matrix6::Zero();
  bool initialized_ = false;
};

}  // namespace avoidlab
