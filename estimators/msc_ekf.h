#pragma once

// The modified spherical coordinates EKF (docs/estimators.md, Modified
// spherical coordinates EKF): Aidala & Hammel's modified polar
// coordinates (1983) in three dimensions (Stallard 1991). The state is
// the object's motion relative to the UAV,
//   y = (theta_dot, phi_dot, r_dot / r, theta, phi, 1 / r),
// in which the bearing (theta, phi) is measured directly (H constant) and
// the observable components -- the angles, their rates and r_dot / r --
// do not depend on 1 / r, which stays unobservable (and so does not
// corrupt them) until the ownship manoeuvres. The prediction is exact:
// y is carried to relative Cartesian coordinates, the object moves by the
// motion model (constant velocity) and the UAV by its known motion, and
// the result is carried back; its Jacobian, and those of the maps that
// report the inertial estimate, come from forward-mode automatic
// differentiation. The motion model's Q enters through the Jacobian of
// the map back. The prior and the bearing-noise belief are those of every
// moving-state filter ([estimator.moving_object], moving_object_prior.h),
// mapped into y to first order.

#include <Eigen/Core>
#include <string_view>

#include "avoidlab/estimators/bearing_model.h"
#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"
#include "avoidlab/estimators/motion_model.h"
#include "avoidlab/estimators/moving_object_options.h"

namespace avoidlab {

class MscEkf final : public Estimator {
 public:
  using Vector6 = MotionModel::Vector6;
  using Matrix6 = MotionModel::Matrix6;

  MscEkf(const EstimatorBeliefs& shared, const MovingObjectOptions& options);

  std::string_view name() const override { return "msc_ekf"; }
  EstimatedState state() const override {
    return EstimatedState::kPositionVelocity;
  }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  // Step 5: restarts at the point with the prior of Initialize.
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Status ReinitializeState(const UavState& uav, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& velocity) override;
  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  Eigen::Vector3d InertialVelocity(const UavState& uav) const override;
  Eigen::Matrix<double, 6, 6> InertialStateCovariance(
      const UavState& uav) const override;
  // y, with theta flagged as an angle.
  NativeEstimate Native() const override;
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  NativeVector NativeOfState(const UavState& uav,
                             const Eigen::Vector3d& position,
                             const Eigen::Vector3d& velocity) const override;
  const Innovation& LastInnovation() const override { return innovation_; }

  // y of the relative position d = p - X and velocity d_dot = v - V, and
  // back; the Jacobian of the map back at y (d(d, d_dot)/dy).
  static Vector6 FromRelative(const Vector6& relative);
  static Vector6 ToRelative(const Vector6& y);
  static Matrix6 ToRelativeJacobian(const Vector6& y);

 private:
  // The prior of [p; v] at relative = p - X with the velocity's mean at
  // `velocity` (inertial), mapped into y.
  Status Start(const UavState& uav, const Eigen::Vector3d& relative,
               const Eigen::Vector3d& velocity);
  // Carries y and P to the UAV `uav` from the one y refers to: a pilot whose
  // velocity jumps within a step (a scripted heading change) or a truth
  // with position noise moves the UAV off its predicted motion.
  void Rereference(const UavState& uav);

  EstimatorBeliefs shared_;
  MovingObjectOptions options_;
  MotionModel motion_;
  BearingModel bearing_;
  Innovation innovation_;
  double e_r_ = 0.0;    // e_R of eq 19 [m]
  UavState reference_;  // the UAV y is relative to
  Vector6 y_ = Vector6::Zero();
  Matrix6 P_ = Matrix6::Zero();
  bool initialized_ = false;
};

}  // namespace avoidlab
