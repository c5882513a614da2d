#include "avoidlab/python/python_estimator.h"

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <cmath>

namespace py = pybind11;

namespace avoidlab::python {
namespace {

// `value` as a float64 array of `rows` x `cols` (cols 0: a vector), or a
// message naming the method and the shape it returned.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols == 0 ? 1 : Cols> ToEigen(
    const py::object& value, const std::string& what) {
  py::array_t<double> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
        value);
  } catch (py::error_already_set&) {
  }
  if (!a) throw std::runtime_error(what + " did not return an array");
  const bool vector = Cols == 0;
  const bool shape_ok =
      vector ? (a.ndim() == 1 && a.shape(0) == Rows)
             : (a.ndim() == 2 && a.shape(0) == Rows && a.shape(1) == Cols);
  if (!shape_ok) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) {
      shape += (i ? ", " : "") + std::to_string(a.shape(i));
    }
    shape += a.ndim() == 1 ? ",)" : ")";
    throw std::runtime_error(
        fmt::format("{} returned shape {}; expected ({}{})", what, shape, Rows,
                    vector ? "," : ", " + std::to_string(Cols)));
  }
  Eigen::Matrix<double, Rows, Cols == 0 ? 1 : Cols> m;
  const double* data = a.data();
  for (int i = 0; i < Rows; ++i) {
    for (int j = 0; j < (Cols == 0 ? 1 : Cols); ++j) {
      m(i, j) = data[i * (Cols == 0 ? 1 : Cols) + j];
    }
  }
  return m;
}

}  // namespace

PythonEstimator::PythonEstimator(std::string name, py::object object,
                                 std::string error)
    : name_(std::move(name)),
      object_(std::move(object)),
      error_(std::move(error)) {}

PythonEstimator::~PythonEstimator() {
  py::gil_scoped_acquire gil;
  object_ = py::object();
}

template <class Call>
Status PythonEstimator::Guarded(const char* method, const Call& call) {
  if (!error_.empty()) return Status::Error(name_ + ": " + error_);
  py::gil_scoped_acquire gil;
  try {
    call();
    return Status::Ok();
  } catch (py::error_already_set& e) {
    return Status::Error(fmt::format("{}.{}: {}", name_, method, e.what()));
  } catch (std::exception& e) {
    return Status::Error(fmt::format("{}.{}: {}", name_, method, e.what()));
  }
}

Status PythonEstimator::Refresh(const UavState& uav, const char* after) {
  Status s = Guarded("inertial_position", [&] {
    position_ = ToEigen<3, 0>(object_.attr("inertial_position")(uav),
                              name_ + ".inertial_position");
    covariance_ = ToEigen<3, 3>(object_.attr("inertial_covariance")(uav),
                                name_ + ".inertial_covariance");
  });
  if (!s.ok()) return s;
  if (!position_.allFinite() || !covariance_.allFinite()) {
    return Status::Error(
        FailureCode::kNonFinite,
        fmt::format("{}: non-finite estimate after {}", name_, after));
  }
  cached_uav_ = uav.position;
  return Status::Ok();
}

Status PythonEstimator::Initialize(const UavState& uav, const Bearing& first,
                                   double range_guess) {
  innovation_ = {};
  if (Status s =
          Guarded("initialize",
                  [&] { object_.attr("initialize")(uav, first, range_guess); });
      !s.ok()) {
    return s;
  }
  return Refresh(uav, "initialize");
}

Status PythonEstimator::Predict(const UavMotion& motion) {
  cached_uav_.setConstant(NAN);  // the UAV has moved
  return Guarded("predict", [&] { object_.attr("predict")(motion); });
}

Status PythonEstimator::Update(const UavState& uav,
                               const Bearing& measurement) {
  if (!std::isfinite(measurement.azimuth) ||
      !std::isfinite(measurement.elevation)) {
    return Status::Error(FailureCode::kNonFinite,
                         name_ + ": non-finite bearing");
  }
  if (Status s =
          Guarded("update", [&] { object_.attr("update")(uav, measurement); });
      !s.ok()) {
    return s;
  }
  return Refresh(uav, "update");
}

Status PythonEstimator::Reinitialize(const UavState& uav,
                                     const Eigen::Vector3d& inertial_point) {
  if (Status s =
          Guarded("reinitialize",
                  [&] { object_.attr("reinitialize")(uav, inertial_point); });
      !s.ok()) {
    return s;
  }
  return Refresh(uav, "reinitialize");
}

Eigen::Vector3d PythonEstimator::InertialPosition(const UavState& uav) const {
  if (uav.position == cached_uav_) return position_;
  py::gil_scoped_acquire gil;
  try {
    return ToEigen<3, 0>(object_.attr("inertial_position")(uav),
                         name_ + ".inertial_position");
  } catch (std::exception&) {
    return Eigen::Vector3d::Constant(NAN);  // the track reports it
  }
}

Eigen::Matrix3d PythonEstimator::InertialCovariance(const UavState& uav) const {
  if (uav.position == cached_uav_) return covariance_;
  py::gil_scoped_acquire gil;
  try {
    return ToEigen<3, 3>(object_.attr("inertial_covariance")(uav),
                         name_ + ".inertial_covariance");
  } catch (std::exception&) {
    return Eigen::Matrix3d::Constant(NAN);
  }
}

NativeEstimate PythonEstimator::Native() const {
  py::gil_scoped_acquire gil;
  NativeEstimate n;
  try {
    if (!py::hasattr(object_, "native")) {
      n.x = position_;
      n.P = covariance_;
      return n;
    }
    const py::tuple t = object_.attr("native")();
    n.x = ToEigen<3, 0>(t[0], name_ + ".native()[0]");
    n.P = ToEigen<3, 3>(t[1], name_ + ".native()[1]");
    if (t.size() > 2) {
      const py::sequence angle = t[2];
      for (int i = 0; i < 3; ++i) n.angle[i] = angle[i].cast<bool>();
    }
  } catch (std::exception&) {
    n.x.setConstant(NAN);
    n.P.setConstant(NAN);
  }
  return n;
}

Eigen::Vector3d PythonEstimator::NativeOf(const UavState& uav,
                                          const Eigen::Vector3d& object) const {
  py::gil_scoped_acquire gil;
  try {
    if (!py::hasattr(object_, "native_of")) return object;
    return ToEigen<3, 0>(object_.attr("native_of")(uav, object),
                         name_ + ".native_of");
  } catch (std::exception&) {
    return Eigen::Vector3d::Constant(NAN);
  }
}

const Innovation& PythonEstimator::LastInnovation() const {
  py::gil_scoped_acquire gil;
  innovation_ = {};
  try {
    if (!py::hasattr(object_, "last_innovation")) return innovation_;
    const py::object r = object_.attr("last_innovation")();
    if (r.is_none()) return innovation_;
    const py::tuple t = r;
    innovation_.nu = ToEigen<2, 0>(t[0], name_ + ".last_innovation()[0]");
    innovation_.S = ToEigen<2, 2>(t[1], name_ + ".last_innovation()[1]");
    innovation_.applied = t.size() > 2 ? t[2].cast<bool>() : true;
    innovation_.valid = true;
  } catch (std::exception&) {
    innovation_ = {};
  }
  return innovation_;
}

}  // namespace avoidlab::python
