#pragma once

// Estimator (docs/design.md, The estimator interface): estimates one object
// (an obstacle or the destination) from bearings alone. It declares the
// state it carries (state()): the position of a still object, or the
// position and velocity of a moving one. It is given only what a real
// vehicle has: the known UAV state and bearing measurements. Numerical
// trouble comes back as a Status, never as an abort.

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

// What an estimator carries of its object.
enum class EstimatedState {
  kPosition = 0,          // a still object: its position (3 native states)
  kPositionVelocity = 1,  // a moving object: position and velocity (6)
};

// Native states are sized by the estimator, up to six, in fixed-capacity
// storage (no allocation).
inline constexpr int kMaxNativeSize = 6;
using NativeVector =
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxNativeSize, 1>;
using NativeMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0,
                                   kMaxNativeSize, kMaxNativeSize>;

// The estimator's own state and covariance, in its own coordinates (for
// NEES in native coordinates), of the size it chooses (3 for a position
// state). Angles are wrapped; `angle` marks the components whose
// differences wrap to (-pi, pi].
struct NativeEstimate {
  NativeEstimate() = default;
  NativeEstimate(const NativeVector& x_in, const NativeMatrix& P_in)
      : x(x_in), P(P_in) {}
  // Angle flags of the first N components (N <= kMaxNativeSize).
  template <std::size_t N>
  NativeEstimate(const NativeVector& x_in, const NativeMatrix& P_in,
                 const std::array<bool, N>& angle_in)
      : x(x_in), P(P_in) {
    static_assert(N <= kMaxNativeSize);
    for (std::size_t i = 0; i < N; ++i) angle[i] = angle_in[i];
  }

  NativeVector x = NativeVector::Zero(3);
  NativeMatrix P = NativeMatrix::Zero(3, 3);
  std::array<bool, kMaxNativeSize> angle = {};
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
  // kPosition unless the estimator carries a velocity.
  virtual EstimatedState state() const { return EstimatedState::kPosition; }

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
  // Steps 5-6 of a moving state: restart at an inertial position with the
  // position's P0, the velocity's mean at `velocity` with its prior
  // spread. By default (a position state) Reinitialize(uav, position).
  virtual Status ReinitializeState(const UavState& uav,
                                   const Eigen::Vector3d& position,
                                   const Eigen::Vector3d& velocity);

  // The object's inertial position estimate and its 3x3 covariance.
  virtual Eigen::Vector3d InertialPosition(const UavState& uav) const = 0;
  virtual Eigen::Matrix3d InertialCovariance(const UavState& uav) const = 0;
  // The inertial velocity estimate (zero for a position state) and the
  // 6x6 covariance of [position; velocity] (for a position state the
  // position block, the rest zero).
  virtual Eigen::Vector3d InertialVelocity(const UavState& uav) const;
  virtual Eigen::Matrix<double, 6, 6> InertialStateCovariance(
      const UavState& uav) const;
  virtual NativeEstimate Native() const = 0;
  // The true object position (inertial) in the same native coordinates as
  // Native().x, so NEES in native coordinates needs no knowledge of the
  // class. Only the metrics layer, which sees the truth, calls it. A
  // moving-state estimator overrides NativeOfState instead and may return
  // the first three components here.
  virtual Eigen::Vector3d NativeOf(const UavState& uav,
                                   const Eigen::Vector3d& object) const = 0;
  // The true position and velocity in native coordinates, of Native().x's
  // size; by default NativeOf(uav, position).
  virtual NativeVector NativeOfState(const UavState& uav,
                                     const Eigen::Vector3d& position,
                                     const Eigen::Vector3d& velocity) const;
  virtual const Innovation& LastInnovation() const = 0;
};

// Native().x minus NativeOfState(position, velocity), angle components
// wrapped, of Native().x's size.
NativeVector NativeError(
    const Estimator& estimator, const UavState& uav,
    const Eigen::Vector3d& position,
    const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());

}  // namespace avoidlab
