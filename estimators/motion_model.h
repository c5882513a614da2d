#pragma once

// The filter's motion model, apart from any filter (docs/estimators.md,
// Models apart from filters): its own belief of how the object moves, of
// the world's kinds (plant/object_motion.h) -- constant velocity, or nearly
// constant velocity with its white-acceleration density q -- on the
// inertial state x = [p; v]: x' = F x, P' = F P F^T + Q. The world's motion
// is scenario.object_motion; this is the filter's copy, tuned on its own.

#include <Eigen/Core>

#include "avoidlab/plant/object_motion.h"

namespace avoidlab {

class MotionModel {
 public:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  explicit MotionModel(const ObjectMotionModel& belief) : belief_(belief) {}

  // The prediction of (x, P) over dt (exact for the linear model).
  void Predict(double dt, Vector6& x, Matrix6& P) const;
  const ObjectMotionModel& belief() const { return belief_; }

 private:
  ObjectMotionModel belief_;
};

}  // namespace avoidlab
