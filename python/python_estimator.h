#pragma once

// An estimator written in Python behind the C++ seam: every call takes the
// GIL, calls the Python object's method and converts numpy <-> Eigen. A
// Python exception, a result of the wrong shape or a non-finite estimate
// becomes a failed Status with the Python message, so the run fails with
// that reason and the study goes on.

#include <pybind11/pybind11.h>

#include <string>

#include "avoidlab/estimators/estimator.h"

namespace avoidlab::python {

class PythonEstimator final : public Estimator {
 public:
  // `error`: the Python constructor raised; every call then fails with it.
  PythonEstimator(std::string name, pybind11::object object,
                  std::string error = {});
  ~PythonEstimator() override;

  std::string_view name() const override { return name_; }
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess) override;
  Status Predict(const UavMotion& motion) override;
  Status Update(const UavState& uav, const Bearing& measurement) override;
  Status Reinitialize(const UavState& uav,
                      const Eigen::Vector3d& inertial_point) override;
  Eigen::Vector3d InertialPosition(const UavState& uav) const override;
  Eigen::Matrix3d InertialCovariance(const UavState& uav) const override;
  NativeEstimate Native() const override;
  Eigen::Vector3d NativeOf(const UavState& uav,
                           const Eigen::Vector3d& object) const override;
  const Innovation& LastInnovation() const override;

 private:
  // Runs `call` with the GIL; a Python error becomes a failed Status.
  template <class Call>
  Status Guarded(const char* method, const Call& call);
  // Reads the estimate at `uav` (checked: shapes, finite) into the cache.
  Status Refresh(const UavState& uav, const char* after);

  std::string name_;
  pybind11::object object_;
  std::string error_;
  // The estimate read after the last state change, at cached_uav_.
  Eigen::Vector3d cached_uav_ = Eigen::Vector3d::Constant(NAN);
  Eigen::Vector3d position_ = Eigen::Vector3d::Constant(NAN);
  Eigen::Matrix3d covariance_ = Eigen::Matrix3d::Constant(NAN);
  mutable Innovation innovation_;
};

}  // namespace avoidlab::python
