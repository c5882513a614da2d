#pragma once

// An estimator written in Python behind the C++ seam: every call takes the
// GIL, calls the Python object's method and converts numpy <-> Eigen. What
// comes back is checked, and a run fails with a one-line reason naming the
// estimator, the method and what was wrong when
//   - a method raises (failure code exception; the traceback is recorded,
//     python/python_failures.h),
//   - a result has the wrong shape or type, or a non-finite value,
//   - a covariance (inertial_covariance, native()'s P, last_innovation()'s
//     S) is not symmetric or not positive definite.
// The optional methods read by the metrics (native, native_of,
// last_innovation) are tried once when a track starts, so a wrong one fails
// the run at once; a later bad result fails it at the next call.
// An object whose `state` is "position_velocity" estimates a moving object:
// it also gives inertial_velocity (3,) and inertial_state_covariance
// (6, 6), and optionally reinitialize_state(uav, position, velocity) and
// native_of_state(uav, position, velocity); its native() has 6 components
// (by default [position; velocity] with the 6 x 6 covariance).

#include <pybind11/pybind11.h>

#include <string>

#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/estimator_options.h"

namespace avoidlab::python {

class PythonEstimator final : public Estimator {
 public:
  // `error`: the Python constructor raised; every call then fails with it.
  PythonEstimator(std::string name, pybind11::object object,
                  EstimatorRandomKey track, std::string error = {});
  ~PythonEstimator() override;

  std::string_view name() const override { return name_; }
  EstimatedState state() const override {
    return moving_ ? EstimatedState::kPositionVelocity
                   : EstimatedState::kPosition;
  }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Status ReinitializeState(const UavState& uav, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& velocity) override;
  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  Eigen::Vector3d InertialVelocity(const UavState& uav) const override;
  Eigen::Matrix<double, 6, 6> InertialStateCovariance(
      const UavState& uav) const override;
  NativeEstimate Native() const override;
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  NativeVector NativeOfState(const UavState& uav,
                             const Eigen::Vector3d& position,
                             const Eigen::Vector3d& velocity) const override;
  const Innovation& LastInnovation() const override;

 private:
  // Calls the Python method `method` through `call` with the GIL; what it
  // raises or what `call` finds wrong becomes a failed Status.
  template <class Call>
  Status Guarded(const char* method, const Call& call) const;
  // Reads the estimate at `uav` (checked) into the cache.
  Status Refresh(const UavState& uav);
  // The optional methods, tried once at the start of a track.
  Status ProbeOptional(const UavState& uav);
  // A failure an accessor found since the last call that reports one.
  Status TakePending();

  std::string name_;
  pybind11::object object_;
  EstimatorRandomKey track_;
  std::string error_;
  bool has_native_ = false, has_native_of_ = false, has_innovation_ = false;
  bool moving_ = false;  // state == "position_velocity"
  bool has_reinitialize_state_ = false, has_native_of_state_ = false;
  bool innovation_probed_ = false;
  // The estimate read after the last state change, at cached_uav_.
  Eigen::Vector3d cached_uav_ = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d position_ = Eigen::Vector3d::Constant(NAN);
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Constant(NAN);
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Constant(NAN);
  Eigen::Matrix<double, 6, 6> state_covariance_ =
      Eigen::Matrix<double, 6, 6>::Constant(NAN);
  mutable Innovation innovation_;
  mutable Status pending_;
};

}  // namespace avoidlab::python
