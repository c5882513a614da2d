#include "avoidlab/python/python_estimator.h"

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>

#include <Eigen/Cholesky>
#include <cmath>

#include "avoidlab/python/python_failures.h"

namespace py = pybind11;

namespace avoidlab::python {
namespace {

// What a check found wrong with a result: the run fails with `what`.
struct Misbehaviour {
  FailureCode code;
  std::string what;
};

// "(2,)", "(3, 3)".
std::string ShapeText(const py::array& a) {
  std::string shape = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    shape += (i ? ", " : "") + std::to_string(a.shape(i));
  }
  return shape + (a.ndim() == 1 ? ",)" : ")");
}

// `value` as a float64 Rows-vector (Cols 0) or Rows x Cols matrix, finite.
template <int Rows, int Cols>
Eigen::Matrix<double, Rows, Cols == 0 ? 1 : Cols> ToEigen(
    const py::handle& value, const std::string& what) {
  py::array_t<double, py::array::c_style | py::array::forcecast> a;
  try {
    a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
        value);
  } catch (py::error_already_set&) {
  }
  if (!a) {
    throw Misbehaviour{
        FailureCode::kOther,
        fmt::format(
            "{} returned {}, not an array of numbers", what,
            py::str(py::type::of(value).attr("__name__")).cast<std::string>())};
  }
  constexpr bool kVector = Cols == 0;
  constexpr int kCols = kVector ? 1 : Cols;
  const bool shape_ok =
      kVector ? (a.ndim() == 1 && a.shape(0) == Rows)
              : (a.ndim() == 2 && a.shape(0) == Rows && a.shape(1) == Cols);
  if (!shape_ok) {
    throw Misbehaviour{
        FailureCode::kOther,
        fmt::format("{} returned shape {}; expected ({}{})", what, ShapeText(a),
                    Rows, kVector ? "," : ", " + std::to_string(Cols))};
  }
  Eigen::Matrix<double, Rows, kCols> m;
  const double* data = a.data();
  for (int i = 0; i < Rows; ++i) {
    for (int j = 0; j < kCols; ++j) m(i, j) = data[i * kCols + j];
  }
  if (!m.allFinite()) {
    throw Misbehaviour{FailureCode::kNonFinite,
                       fmt::format("{} returned a non-finite value", what)};
  }
  return m;
}

// A covariance must be symmetric (to 1e-9 of its largest entry) and
// positive definite (a Cholesky factorisation exists).
template <int N>
void CheckCovariance(const Eigen::Matrix<double, N, N>& P,
                     const std::string& what) {
  const double scale = P.cwiseAbs().maxCoeff();
  const double asymmetry = (P - P.transpose()).cwiseAbs().maxCoeff();
  if (asymmetry > 1e-9 * scale) {
    throw Misbehaviour{
        FailureCode::kNotPositiveDefinite,
        fmt::format("{} is not symmetric (largest |P - P^T| {:.3g}, {:.3g} of "
                    "its largest entry)",
                    what, asymmetry, asymmetry / scale)};
  }
  const Eigen::LLT<Eigen::Matrix<double, N, N>> llt(0.5 * (P + P.transpose()));
  if (llt.info() != Eigen::Success) {
    throw Misbehaviour{FailureCode::kNotPositiveDefinite,
                       fmt::format("{} is not positive definite", what)};
  }
}

// What native() or last_innovation() returned: a tuple or list of 2 or 3
// items (`expected` names them for the message).
py::sequence Items(const py::object& value, const std::string& where,
                   const char* expected) {
  if (!py::isinstance<py::tuple>(value) && !py::isinstance<py::list>(value)) {
    throw Misbehaviour{FailureCode::kOther,
                       fmt::format("{} returned no {} tuple", where, expected)};
  }
  const py::sequence items = value;
  if (items.size() != 2 && items.size() != 3) {
    throw Misbehaviour{FailureCode::kOther,
                       fmt::format("{} returned {} items; expected {}", where,
                                   items.size(), expected)};
  }
  return items;
}

// "RuntimeError: the filter gave up" (the first line of the message).
std::string ExceptionLine(const py::error_already_set& e) {
  std::string type = "exception";
  std::string message;
  try {
    type = py::str(e.type().attr("__name__")).cast<std::string>();
    message = py::str(e.value()).cast<std::string>();
  } catch (...) {
  }
  const std::size_t newline = message.find('\n');
  if (newline != std::string::npos)
    message = message.substr(0, newline) + " ...";
  return message.empty() ? type : type + ": " + message;
}

std::string FormatTraceback(const py::error_already_set& e) {
  try {
    const py::list lines =
        py::module_::import("traceback")
            .attr("format_exception")(e.type(), e.value(), e.trace());
    std::string text;
    for (const py::handle line : lines) text += line.cast<std::string>();
    return text;
  } catch (...) {
    return ExceptionLine(e) + "\n";
  }
}

}  // namespace

PythonEstimator::PythonEstimator(std::string name, py::object object,
                                 EstimatorRandomKey track, std::string error)
    : name_(std::move(name)),
      object_(std::move(object)),
      track_(track),
      error_(std::move(error)) {
  if (object_ && !object_.is_none()) {
    py::gil_scoped_acquire gil;
    has_native_ = py::hasattr(object_, "native");
    has_native_of_ = py::hasattr(object_, "native_of");
    has_innovation_ = py::hasattr(object_, "last_innovation");
    has_reinitialize_state_ = py::hasattr(object_, "reinitialize_state");
    has_native_of_state_ = py::hasattr(object_, "native_of_state");
    const py::object state = py::getattr(object_, "state", py::none());
    const std::string text = state.is_none()
                                 ? std::string("position")
                                 : py::str(state).cast<std::string>();
    moving_ = text == "position_velocity";
    if (!moving_ && text != "position" && error_.empty()) {
      error_ = fmt::format(
          "{}.state is '{}'; expected 'position' or 'position_velocity'", name_,
          text);
    }
  }
}

PythonEstimator::~PythonEstimator() {
  py::gil_scoped_acquire gil;
  object_ = py::object();
}

template <class Call>
Status PythonEstimator::Guarded(const char* method, const Call& call) const {
  if (!error_.empty()) return Status::Error(FailureCode::kException, error_);
  const std::string where = name_ + "." + method;
  py::gil_scoped_acquire gil;
  try {
    call(where);
    return Status::Ok();
  } catch (py::error_already_set& e) {
    RecordPythonFailure({where, track_, FormatTraceback(e)});
    return Status::Error(
        FailureCode::kException,
        fmt::format("{} raised {} (traceback in tracebacks.txt)", where,
                    ExceptionLine(e)));
  } catch (const Misbehaviour& m) {
    return Status::Error(m.code, m.what);
  } catch (const std::exception& e) {
    return Status::Error(FailureCode::kOther,
                         fmt::format("{}: {}", where, e.what()));
  }
}

Status PythonEstimator::TakePending() {
  Status s = std::move(pending_);
  pending_ = Status::Ok();
  return s;
}

Status PythonEstimator::Refresh(const UavState& uav) {
  if (Status s = Guarded("inertial_position",
                         [&](const std::string& where) {
                           position_ = ToEigen<3, 0>(
                               object_.attr("inertial_position")(uav), where);
                         });
      !s.ok()) {
    return s;
  }
  if (Status s = Guarded("inertial_covariance",
                         [&](const std::string& where) {
                           covariance_ = ToEigen<3, 3>(
                               object_.attr("inertial_covariance")(uav), where);
                           CheckCovariance<3>(covariance_, where);
                         });
      !s.ok()) {
    return s;
  }
  if (moving_) {
    if (Status s = Guarded("inertial_velocity",
                           [&](const std::string& where) {
                             velocity_ = ToEigen<3, 0>(
                                 object_.attr("inertial_velocity")(uav), where);
                           });
        !s.ok()) {
      return s;
    }
    if (Status s = Guarded("inertial_state_covariance",
                           [&](const std::string& where) {
                             state_covariance_ = ToEigen<6, 6>(
                                 object_.attr("inertial_state_covariance")(uav),
                                 where);
                             CheckCovariance<6>(state_covariance_, where);
                           });
        !s.ok()) {
      return s;
    }
  }
  cached_uav_ = uav.position;
  return Status::Ok();
}

Status PythonEstimator::ProbeOptional(const UavState& uav) {
  if (has_native_) {
    Native();
    if (Status s = TakePending(); !s.ok()) return s;
  }
  if (has_native_of_) {
    NativeOf(uav, position_);
    if (Status s = TakePending(); !s.ok()) return s;
  }
  if (moving_ && has_native_of_state_) {
    NativeOfState(uav, position_, velocity_);
    if (Status s = TakePending(); !s.ok()) return s;
  }
  return Status::Ok();
}

Status PythonEstimator::Initialize(const UavState& uav, const Bearing& first,
                                   double range_guess) {
  innovation_ = {};
  pending_ = Status::Ok();
  innovation_probed_ = false;
  if (Status s = Guarded("initialize",
                         [&](const std::string&) {
                           object_.attr("initialize")(uav, first, range_guess);
                         });
      !s.ok()) {
    return s;
  }
  if (Status s = Refresh(uav); !s.ok()) return s;
  return ProbeOptional(uav);
}

Status PythonEstimator::Predict(const UavMotion& motion) {
  if (Status s = TakePending(); !s.ok()) return s;
  cached_uav_.setConstant(NAN);  // the UAV has moved
  return Guarded("predict",
                 [&](const std::string&) { object_.attr("predict")(motion); });
}

Status PythonEstimator::Update(const UavState& uav,
                               const Bearing& measurement) {
  if (Status s = TakePending(); !s.ok()) return s;
  if (!std::isfinite(measurement.azimuth) ||
      !std::isfinite(measurement.elevation)) {
    return Status::Error(FailureCode::kNonFinite,
                         name_ + ": non-finite bearing");
  }
  if (Status s = Guarded("update",
                         [&](const std::string&) {
                           object_.attr("update")(uav, measurement);
                         });
      !s.ok()) {
    return s;
  }
  if (Status s = Refresh(uav); !s.ok()) return s;
  if (has_innovation_ && !innovation_probed_) {
    innovation_probed_ = true;
    LastInnovation();
    return TakePending();
  }
  return Status::Ok();
}

Status PythonEstimator::Reinitialize(const UavState& uav,
                                     const Eigen::Vector3d& inertial_point) {
  if (Status s = TakePending(); !s.ok()) return s;
  if (Status s = Guarded("reinitialize",
                         [&](const std::string&) {
                           object_.attr("reinitialize")(uav, inertial_point);
                         });
      !s.ok()) {
    return s;
  }
  return Refresh(uav);
}

Status PythonEstimator::ReinitializeState(const UavState& uav,
                                          const Eigen::Vector3d& position,
                                          const Eigen::Vector3d& velocity) {
  if (!moving_ || !has_reinitialize_state_) {
    return Reinitialize(uav, position);
  }
  if (Status s = TakePending(); !s.ok()) return s;
  if (Status s = Guarded("reinitialize_state",
                         [&](const std::string&) {
                           object_.attr("reinitialize_state")(uav, position,
                                                              velocity);
                         });
      !s.ok()) {
    return s;
  }
  return Refresh(uav);
}

Eigen::Vector3d PythonEstimator::InertialVelocity(const UavState& uav) const {
  if (!moving_) return Eigen::Vector3d::Zero();
  if (uav.position == cached_uav_) return velocity_;
  Eigen::Vector3d v = Eigen::Vector3d::Constant(NAN);
  Status s = Guarded("inertial_velocity", [&](const std::string& where) {
    v = ToEigen<3, 0>(object_.attr("inertial_velocity")(uav), where);
  });
  if (!s.ok() && pending_.ok()) pending_ = std::move(s);
  return v;
}

Eigen::Matrix<double, 6, 6> PythonEstimator::InertialStateCovariance(
    const UavState& uav) const {
  if (!moving_) return Estimator::InertialStateCovariance(uav);
  if (uav.position == cached_uav_) return state_covariance_;
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Constant(NAN);
  Status s =
      Guarded("inertial_state_covariance", [&](const std::string& where) {
        P = ToEigen<6, 6>(object_.attr("inertial_state_covariance")(uav),
                          where);
        CheckCovariance<6>(P, where);
      });
  if (!s.ok()) {
    P.setConstant(NAN);
    if (pending_.ok()) pending_ = std::move(s);
  }
  return P;
}

Eigen::Vector3d PythonEstimator::InertialPosition(const UavState& uav) const {
  if (uav.position == cached_uav_) return position_;
  Eigen::Vector3d x = Eigen::Vector3d::Constant(NAN);
  Status s = Guarded("inertial_position", [&](const std::string& where) {
    x = ToEigen<3, 0>(object_.attr("inertial_position")(uav), where);
  });
  if (!s.ok() && pending_.ok()) pending_ = std::move(s);
  return x;
}

Eigen::Matrix3d PythonEstimator::InertialCovariance(const UavState& uav) const {
  if (uav.position == cached_uav_) return covariance_;
  Eigen::Matrix3d P = Eigen::Matrix3d::Constant(NAN);
  Status s = Guarded("inertial_covariance", [&](const std::string& where) {
    P = ToEigen<3, 3>(object_.attr("inertial_covariance")(uav), where);
    CheckCovariance<3>(P, where);
  });
  if (!s.ok()) {
    P.setConstant(NAN);
    if (pending_.ok()) pending_ = std::move(s);
  }
  return P;
}

namespace {

// native()'s (x, P[, angle flags]) of N components into n.
template <int N>
void ReadNative(const py::object& value, const std::string& where,
                NativeEstimate& n) {
  const py::sequence t = Items(value, where, "(x, P[, angle flags])");
  n.x = ToEigen<N, 0>(t[0], where + "()[0]");
  const Eigen::Matrix<double, N, N> P = ToEigen<N, N>(t[1], where + "()[1]");
  CheckCovariance<N>(P, where + "()[1]");
  n.P = P;
  if (t.size() == 3) {
    const py::sequence angle = t[2];
    if (angle.size() != N) {
      throw Misbehaviour{
          FailureCode::kOther,
          fmt::format("{}()[2] must hold {} angle flags", where, N)};
    }
    for (int i = 0; i < N; ++i) n.angle[i] = angle[i].cast<bool>();
  }
}

}  // namespace

NativeEstimate PythonEstimator::Native() const {
  NativeEstimate n;
  if (!has_native_) {
    if (moving_) {
      n.x.resize(6);
      n.x << position_, velocity_;
      n.P = state_covariance_;
    } else {
      n.x = position_;
      n.P = covariance_;
    }
    return n;
  }
  Status s = Guarded("native", [&](const std::string& where) {
    const py::object value = object_.attr("native")();
    if (moving_) {
      ReadNative<6>(value, where, n);
    } else {
      ReadNative<3>(value, where, n);
    }
  });
  if (!s.ok()) {
    n.x.setConstant(NAN);
    n.P.setConstant(NAN);
    if (pending_.ok()) pending_ = std::move(s);
  }
  return n;
}

NativeVector PythonEstimator::NativeOfState(
    const UavState& uav, const Eigen::Vector3d& position,
    const Eigen::Vector3d& velocity) const {
  if (!moving_) return Estimator::NativeOfState(uav, position, velocity);
  NativeVector x(6);
  if (!has_native_of_state_) {
    x << position, velocity;
    return x;
  }
  Status s = Guarded("native_of_state", [&](const std::string& where) {
    x = ToEigen<6, 0>(object_.attr("native_of_state")(uav, position, velocity),
                      where);
  });
  if (!s.ok()) {
    x.setConstant(NAN);
    if (pending_.ok()) pending_ = std::move(s);
  }
  return x;
}

Eigen::Vector3d PythonEstimator::NativeOf(const UavState& uav,
                                          const Eigen::Vector3d& object) const {
  if (!has_native_of_) return object;
  Eigen::Vector3d x = Eigen::Vector3d::Constant(NAN);
  Status s = Guarded("native_of", [&](const std::string& where) {
    x = ToEigen<3, 0>(object_.attr("native_of")(uav, object), where);
  });
  if (!s.ok()) {
    x.setConstant(NAN);
    if (pending_.ok()) pending_ = std::move(s);
  }
  return x;
}

const Innovation& PythonEstimator::LastInnovation() const {
  innovation_ = {};
  if (!has_innovation_) return innovation_;
  Innovation read;
  Status s = Guarded("last_innovation", [&](const std::string& where) {
    const py::object r = object_.attr("last_innovation")();
    if (r.is_none()) return;
    const py::sequence t = Items(r, where, "None or (nu, S[, applied])");
    read.nu = ToEigen<2, 0>(t[0], where + "()[0]");
    read.S = ToEigen<2, 2>(t[1], where + "()[1]");
    CheckCovariance<2>(read.S, where + "()[1]");
    read.applied = t.size() == 3 ? t[2].cast<bool>() : true;
    read.valid = true;
  });
  if (s.ok()) {
    innovation_ = read;
  } else if (pending_.ok()) {
    pending_ = std::move(s);
  }
  return innovation_;
}

}  // namespace avoidlab::python
