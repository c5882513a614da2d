#pragma once

// The filter's motion model, apart from any filter (docs/estimators.md,
// Models apart from filters): its own belief of how the object moves, of
// the world's kinds (plant/object_motion.h), as a linear Gaussian model
// x' = F x, P' = F P F^T + Q that every filter algorithm applies the same
// way (Transition F, Noise Q, Predict exactly):
//   StaticMotionModel  x = p, F = I, Q = q dt I: a still object whose
//                      position may wander with the filter's own density q
//                      [m^2/s] (0: exactly still)
//   MotionModel        x = [p; v], constant velocity, or nearly constant
//                      velocity with its white-acceleration density q
// The world's motion is scenario.object_motion; this is the filter's copy,
// tuned on its own.

#include <Eigen/Core>

#include "avoidlab/plant/object_motion.h"

namespace avoidlab {

class StaticMotionModel {
 public:
  static constexpr int kStates = 3;
  explicit StaticMotionModel(double q) : q_(q) {}

  Eigen::Matrix3d Transition(double) const {
    return Eigen::Matrix3d::Identity();
  }
  Eigen::Matrix3d Noise(double dt) const {
    return Eigen::Matrix3d::Identity() * (q_ * dt);
  }
  // x unchanged, P + q dt I (exact).
  void Predict(double dt, Eigen::Vector3d&, Eigen::Matrix3d& P) const {
    P.diagonal().array() += q_ * dt;
  }

 private:
  double q_;
};

class MotionModel {
 public:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  static constexpr int kStates = 6;

  explicit MotionModel(const ObjectMotionModel& belief) : belief_(belief) {}

  // The prediction of (x, P) over dt (exact for the linear model).
  Matrix6 Transition(double dt) const { return belief_.Transition(dt); }
  Matrix6 Noise(double dt) const { return belief_.Noise(dt); }
  void Predict(double dt, Vector6& x, Matrix6& P) const;
  const ObjectMotionModel& belief() const { return belief_; }

 private:
  ObjectMotionModel belief_;
};

}  // namespace avoidlab
