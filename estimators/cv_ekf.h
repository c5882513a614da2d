#pragma once

// The constant-velocity EKF (docs/estimators.md, Constant-velocity EKF): an
// EKF on the object's inertial position and velocity x = [p; v], built
// from the two models apart from it -- the motion model (motion_model.h:
// constant or nearly constant velocity) and the bearing model
// (bearing_model.h: eq 6b-6c, its Jacobian, R of eq 16-17 or a constant
// sigma). The known UAV state enters only the measurement, d = p - X. The
// start, the prediction and the restart are those of every Gaussian
// moving-state filter (gaussian_moving_filter.h); its own is the update:
// H = [dh/dp 0], Joseph form (eq 26).

#include <string_view>

#include "avoidlab/estimators/gaussian_moving_filter.h"

namespace avoidlab {

class CvEkf final : public GaussianMovingFilter {
 public:
  CvEkf(const EstimatorBeliefs& shared, const MovingObjectOptions& options)
      : GaussianMovingFilter(shared, options) {}

  std::string_view name() const override { return "cv_ekf"; }

 private:
  Status Correct(const UavState& uav, const Bearing& z, double range,
                 Vector6& x, Matrix6& P) override;
};

}  // namespace avoidlab
