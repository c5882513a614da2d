#pragma once

// Estimator (docs/design.md, The estimator interface): estimates one stationary
// object (an obstacle or the destination) from bearings alone. It is given
// only what a real vehicle has: the known UAV state and bearing measurements.
// Numerical trouble comes back as a Status, never as an abort.

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "avoidlab/common/status.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

// The known UAV motion over one prediction interval [t, t + dt]: the state at
// t and the (constant) acceleration applied over the interval.
struct UavMotion {
  UavState start;
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double dt = 0.0;

  // UAV velocity at time tau in [0, dt] into the interval.
  Eigen::Vector3d VelocityAt(double tau) const {
    return start.velocity + acceleration * tau;
  }
};

// The estimator's own state and covariance, in its own coordinates (for
// NEES in native coordinates). Angles are wrapped; `angle` marks the
// components whose differences wrap to (-pi, pi].
struct NativeEstimate {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
  std::array<bool, 3> angle = {false, false, false};
};

// The innovation of the last measurement update: the bearing minus its
// prediction from the state before the update (azimuth wrapped) and its
// predicted covariance S = H P H^T + R, for NIS. `applied` says whether the
// state was corrected with it (false when the update failed, or when a batch
// estimator only stored the bearing).
struct Innovation {
  Eigen::Vector2d nu = Eigen::Vector2d::Zero();
  Eigen::Matrix2d S = Eigen::Matrix2d::Zero();
  bool valid = false;  // an update has computed it since Initialize
  bool applied = false;
};

class Estimator {
 public:
  virtual ~Estimator() = default;

  virtual std::string_view name() const = 0;

  // Paper Steps 1-2: state from the first bearing and the range guess, P0.
  virtual Status Initialize(const UavState& uav, const Bearing& first,
                            double range_guess) = 0;
  // Time update over one interval (eq 22-23).
  virtual Status Predict(const UavMotion& motion) = 0;
  // Measurement update with one bearing taken at UAV state `uav` (eq 24-26).
  virtual Status Update(const UavState& uav, const Bearing& measurement) = 0;
  // Paper Steps 5-6: restart at an inertial point with the initial P0.
  virtual Status Reinitialize(const UavState& uav,
                              const Eigen::Vector3d& inertial_point) = 0;

  // The object's inertial position estimate and its 3x3 covariance.
  virtual Eigen::Vector3d InertialPosition(const UavState& uav) const = 0;
  virtual Eigen::Matrix3d InertialCovariance(const UavState& uav) const = 0;
  virtual NativeEstimate Native() const = 0;
  // The true object position (inertial) in the same native coordinates as
  // Native().x, so NEES in native coordinates needs no knowledge of the
  // class. Only the metrics layer, which sees the truth, calls it.
  virtual Eigen::Vector3d NativeOf(const UavState& uav,
                                   const Eigen::Vector3d& object) const = 0;
  virtual const Innovation& LastInnovation() const = 0;
};

// Native().x minus NativeOf(object), angle components wrapped.
Eigen::Vector3d NativeError(const Estimator& estimator, const UavState& uav,
                            const Eigen::Vector3d& object);

}  // namespace avoidlab
