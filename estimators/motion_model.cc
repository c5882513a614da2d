#include "avoidlab/estimators/motion_model.h"

namespace avoidlab {

void MotionModel::Predict(double dt, Vector6& x, Matrix6& P) const {
  const Matrix6 F = belief_.Transition(dt);
  x = F * x;
  P = F * P * F.transpose() + belief_.Noise(dt);
  P = 0.5 * (P + P.transpose()).eval();
}

}  // namespace avoidlab
