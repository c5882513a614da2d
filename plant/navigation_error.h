#pragma once

// The UAV's navigation error (docs/world.md, Navigation error): what the
// avionics believe of the UAV's own state differs from the truth by a
// first-order Gauss-Markov error on each axis of the position, the
// velocity and the attitude,
//   e_0 = sigma w_0,  e_{k+1} = phi e_k + sqrt(1 - phi^2) sigma w_{k+1},
//   phi = exp(-dt / correlation_time_s)  (0: a fresh error every step),
// stationary with std sigma. The estimators and guidance see the believed
// position and velocity, and the camera's bearings turned by the attitude
// error; the truth flies on. Draws come from their own stream
// (Stream::kNavigation), so switching it on leaves every other draw as it
// was.

#include <Eigen/Core>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/status.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

struct NavigationErrorOptions {
  double position_sigma = 0.0;      // each axis [m]
  double velocity_sigma = 0.0;      // each axis [m/s]
  double attitude_sigma_deg = 0.0;  // roll, pitch and yaw [deg]
  double correlation_time_s = 0.0;  // Gauss-Markov time constant [s]

  bool enabled() const {
    return position_sigma > 0.0 || velocity_sigma > 0.0 ||
           attitude_sigma_deg > 0.0;
  }
  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "navigation"); }
};

// The error process of one run, advanced one step at a time.
class NavigationError {
 public:
  // Keeps a reference to `streams`: it must outlive the error.
  NavigationError(const NavigationErrorOptions& options,
                  const RandomStreams& streams, double dt);
  NavigationError(const NavigationErrorOptions&, RandomStreams&&,
                  double) = delete;

  // The error of step k; steps are taken in order, k = 0, 1, ...
  void Advance(long long k);
  // The state the avionics believe: the truth plus the error.
  UavState Believed(const UavState& truth) const;
  // A bearing as the camera, turned by the attitude error, reports it.
  Bearing Turned(const Bearing& bearing) const;

  const Eigen::Vector3d& position_error() const { return position_; }
  const Eigen::Vector3d& velocity_error() const { return velocity_; }
  const Eigen::Vector3d& attitude_error() const { return attitude_; }

 private:
  NavigationErrorOptions options_;
  const RandomStreams& streams_;
  double phi_;
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d attitude_ = Eigen::Vector3d::Zero();  // [rad]
};

}  // namespace avoidlab
