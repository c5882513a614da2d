#pragma once

// The constant-velocity UKF (docs/estimators.md, Constant-velocity UKF): an
// unscented Kalman filter on the object's inertial position and velocity
// x = [p; v] (6 states, 13 sigma points of the scaled unscented transform,
// unscented_transform.h, [estimator.ukf]), on the two models apart from
// any filter. The start, the prediction (the motion model is linear, so its
// unscented prediction is F x, F P F^T + Q exactly, applied in closed form)
// and the restart are those of every Gaussian moving-state filter
// (gaussian_moving_filter.h); its own is the update, the bearing model
// pushed through the sigma points.

#include <string_view>

#include "avoidlab/estimators/gaussian_moving_filter.h"
#include "avoidlab/estimators/ukf_options.h"
#include "avoidlab/estimators/unscented_transform.h"

namespace avoidlab {

class CvUkf final : public GaussianMovingFilter {
 public:
  static constexpr int kStates = 6;
  static constexpr int kPoints = 2 * kStates + 1;

  CvUkf(const EstimatorBeliefs& shared, const UkfOptions& ukf,
        const MovingObjectOptions& model)
      : GaussianMovingFilter(shared, model),
        weights_(UnscentedWeights::Of(ukf, kStates)) {}

  std::string_view name() const override { return "cv_ukf"; }

 private:
  Status Correct(const UavState& uav, const Bearing& z, double range,
                 Vector6& x, Matrix6& P) override;

  UnscentedWeights weights_;
};

}  // namespace avoidlab
