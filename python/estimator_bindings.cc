// What an estimator written in Python is given and how it is registered:
// UavState, Bearing, UavMotion, EstimatorBeliefs (each constructible, so an
// estimator can be unit-tested and timed outside a study), register_estimator
// and the registry's list, and the run-time conformance checks.

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/python/bindings.h"
#include "avoidlab/python/python_estimator.h"
#include "avoidlab/python/python_failures.h"
#include "avoidlab/python/python_options.h"
#ifdef AVOIDLAB_WITH_CONFORMANCE
#include "avoidlab/testing/runtime_conformance.h"
#endif

namespace py = pybind11;

namespace avoidlab::python {
namespace {

// One declared field: a dict made by avoidlab.Real, Integer, Boolean or
// Text (the package checks that it is one).
PythonField FieldOf(const std::string& name, const py::dict& d) {
  using Kind = PythonField::Kind;
  PythonField f;
  f.name = name;
  const std::string kind = d["kind"].cast<std::string>();
  f.doc = d.contains("doc") ? d["doc"].cast<std::string>() : "";
  f.unit = d.contains("unit") ? d["unit"].cast<std::string>() : "";
  if (d.contains("search") && !d["search"].is_none()) {
    const py::tuple t = d["search"];
    f.tunable =
        Tunable{t[1].cast<double>(), t[2].cast<double>(),
                t[0].cast<std::string>() == "log" ? SearchScale::kLog
                                                  : SearchScale::kLinear,
                t.size() < 4 || t[3].cast<bool>()};
  }
  if (kind == "real") {
    f.kind = Kind::kReal;
    f.real = d["default"].cast<double>();
    f.range = {d["lo"].cast<double>(), d["hi"].cast<double>(),
               d["lo_open"].cast<bool>(), d["hi_open"].cast<bool>()};
  } else if (kind == "integer") {
    f.kind = Kind::kInteger;
    f.integer = d["default"].cast<long long>();
    f.lo = d["lo"].cast<long long>();
    f.hi = d["hi"].cast<long long>();
  } else if (kind == "boolean") {
    f.kind = Kind::kBoolean;
    f.boolean = d["default"].cast<bool>();
  } else {
    f.kind = Kind::kText;
    f.text = d["default"].cast<std::string>();
  }
  return f;
}

// A numpy 3-vector (or any 3 numbers) as an Eigen vector.
Eigen::Vector3d Vector3Of(const py::handle& value, const char* what) {
  const auto a =
      py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(
          value);
  if (!a || a.ndim() != 1 || a.shape(0) != 3) {
    throw py::value_error(std::string(what) + ": expected 3 numbers");
  }
  return {a.at(0), a.at(1), a.at(2)};
}

py::dict OptionsDict(const PythonOptions& options) {
  using Kind = PythonField::Kind;
  py::dict d;
  for (const PythonField& f : options.fields()) {
    switch (f.kind) {
      case Kind::kReal:
        d[f.name.c_str()] = f.real;
        break;
      case Kind::kInteger:
        d[f.name.c_str()] = f.integer;
        break;
      case Kind::kBoolean:
        d[f.name.c_str()] = f.boolean;
        break;
      case Kind::kText:
        d[f.name.c_str()] = f.text;
        break;
    }
  }
  return d;
}

// Registers a Python estimator: `factory(beliefs, options)` makes one per
// track; `fields` declares its section [estimator.<name>], checked by the
// registry like a C++ one (names, defaults, search bounds).
void RegisterPythonEstimator(const std::string& name,
                             const std::string& description,
                             const py::object& factory, const py::dict& fields,
                             const std::vector<std::string>& reads,
                             const NativeComponents& native_components,
                             bool moving) {
  auto declaration = std::make_shared<PythonSectionDeclaration>();
  for (const auto& [key, value] : fields) {
    declaration->fields.push_back(
        FieldOf(key.cast<std::string>(), value.cast<py::dict>()));
  }
  EstimatorRegistration e{.name = name,
                          .description = description,
                          .state = moving ? EstimatedState::kPositionVelocity
                                          : EstimatedState::kPosition,
                          .native_components = native_components,
                          .one_worker = true};
  for (const std::string& group : reads) {
    const auto it =
        std::find(kSharedBeliefNames.begin(), kSharedBeliefNames.end(), group);
    if (it == kSharedBeliefNames.end()) {
      throw py::value_error(fmt::format(
          "estimator {}: reads: '{}' is not a group of shared beliefs; the "
          "groups: {}",
          name, group, fmt::join(kSharedBeliefNames, ", ")));
    }
    e.reads.push_back(
        static_cast<SharedBelief>(it - kSharedBeliefNames.begin()));
  }
  const SectionIdentity identity{&typeid(PythonOptions), declaration.get()};
  const bool has_options = !declaration->fields.empty();
  if (has_options) {
    e.sections.push_back({name, "Options of the Python estimator " + name + ".",
                          std::make_shared<PythonOptions>(declaration)});
  }
  // Kept for the life of the process: the registry outlives the
  // interpreter's objects otherwise.
  auto* held = new py::object(factory);
  e.make = [name, held, identity, has_options](
               const EstimatorBeliefs& shared,
               const EstimatorSections& own) -> std::unique_ptr<Estimator> {
    py::gil_scoped_acquire gil;
    const std::string where = name + "(beliefs, options)";
    try {
      py::dict options;
      if (has_options) {
        options =
            OptionsDict(static_cast<const PythonOptions&>(own.Find(identity)));
      }
      py::object object = (*held)(shared, options);
      return std::make_unique<PythonEstimator>(name, object, shared.random_key);
    } catch (py::error_already_set& ex) {
      py::list lines =
          py::module_::import("traceback")
              .attr("format_exception")(ex.type(), ex.value(), ex.trace());
      std::string traceback;
      for (const py::handle line : lines) traceback += line.cast<std::string>();
      RecordPythonFailure({where, shared.random_key, traceback});
      std::string message = py::str(ex.value()).cast<std::string>();
      message = message.substr(0, message.find('\n'));
      return std::make_unique<PythonEstimator>(
          name, py::none(), shared.random_key,
          fmt::format("{} raised {}{} (traceback in tracebacks.txt)", where,
                      py::str(ex.type().attr("__name__")).cast<std::string>(),
                      message.empty() ? "" : ": " + message));
    }
  };
  ThrowIfError(RegisterEstimator(std::move(e)));
}

}  // namespace

void BindEstimators(py::module_& m) {
  py::class_<UavState>(m, "UavState",
                       "The UAV's known state: position, velocity (numpy "
                       "3-vectors, F_I).")
      .def(py::init([](const py::object& position, const py::object& velocity) {
             UavState s;
             s.position = position.is_none() ? Eigen::Vector3d::Zero()
                                             : Vector3Of(position, "position");
             s.velocity = velocity.is_none() ? Eigen::Vector3d::Zero()
                                             : Vector3Of(velocity, "velocity");
             return s;
           }),
           py::arg("position") = py::none(), py::arg("velocity") = py::none())
      .def_property(
          "position", [](const UavState& s) { return s.position; },
          [](UavState& s, const py::object& v) {
            s.position = Vector3Of(v, "position");
          })
      .def_property(
          "velocity", [](const UavState& s) { return s.velocity; },
          [](UavState& s, const py::object& v) {
            s.velocity = Vector3Of(v, "velocity");
          });
  py::class_<Bearing>(m, "Bearing", "A bearing: azimuth and elevation [rad].")
      .def(py::init<double, double>(), py::arg("azimuth"), py::arg("elevation"))
      .def_readwrite("azimuth", &Bearing::azimuth)
      .def_readwrite("elevation", &Bearing::elevation);
  py::class_<UavMotion>(m, "UavMotion",
                        "One prediction interval: start (UavState), the "
                        "constant acceleration over it, dt [s].")
      .def(py::init([](const UavState& start, const py::object& acceleration,
                       double dt) {
             return UavMotion{start,
                              acceleration.is_none()
                                  ? Eigen::Vector3d::Zero().eval()
                                  : Vector3Of(acceleration, "acceleration"),
                              dt};
           }),
           py::arg("start"), py::arg("acceleration") = py::none(),
           py::arg("dt"))
      .def_readwrite("start", &UavMotion::start)
      .def_property(
          "acceleration", [](const UavMotion& m) { return m.acceleration; },
          [](UavMotion& m, const py::object& v) {
            m.acceleration = Vector3Of(v, "acceleration");
          })
      .def_readwrite("dt", &UavMotion::dt)
      .def("velocity_at", &UavMotion::VelocityAt, py::arg("tau"));
  py::class_<EstimatorBeliefs>(
      m, "EstimatorBeliefs",
      "The beliefs every estimator is given ([estimator] of the config).")
      .def(py::init([](const py::object& config,
                       std::tuple<std::uint64_t, std::uint64_t, std::uint64_t>
                           random_key) {
             // An avoidlab.Config, or the core it wraps.
             const py::object core =
                 py::hasattr(config, "_core") ? config.attr("_core") : config;
             EstimatorBeliefs b =
                 core.is_none() ? EstimatorBeliefs{}
                                : static_cast<const EstimatorBeliefs&>(
                                      core.cast<const Config&>().estimator);
             b.random_key = {std::get<0>(random_key), std::get<1>(random_key),
                             std::get<2>(random_key)};
             return b;
           }),
           py::arg("config") = py::none(),
           py::arg("random_key") = std::make_tuple(0, 0, 0),
           "The shared beliefs of `config`'s [estimator] section (default: "
           "the built-in config), with the track key random_key = (seed, "
           "run, object).")
      .def_readonly("q_range", &EstimatorBeliefs::q_range)
      .def_readonly("q_azimuth", &EstimatorBeliefs::q_azimuth)
      .def_readonly("q_elevation", &EstimatorBeliefs::q_elevation)
      .def_readonly("a1", &EstimatorBeliefs::a1)
      .def_readonly("a2", &EstimatorBeliefs::a2)
      .def_readonly("a3", &EstimatorBeliefs::a3)
      .def_readonly("e_r_fraction", &EstimatorBeliefs::e_r_fraction)
      .def_readonly("e_r", &EstimatorBeliefs::e_r)
      .def("range_scale", &EstimatorBeliefs::RangeScale, py::arg("range_guess"),
           "e_R of eq 19 for a track started at range_guess [m]: e_r when "
           "it is positive, else e_r_fraction * range_guess.")
      .def_readonly("m0", &EstimatorBeliefs::m0)
      .def_readonly("delta", &EstimatorBeliefs::delta)
      .def_readonly("width_of_view_deg", &EstimatorBeliefs::width_of_view_deg)
      .def_readonly("min_range", &EstimatorBeliefs::min_range)
      .def_property_readonly(
          "random_key",
          [](const EstimatorBeliefs& b) {
            return py::make_tuple(b.random_key.seed, b.random_key.run,
                                  b.random_key.object);
          },
          "(seed, run, object): the key of this track's own random stream, "
          "for an estimator that draws random numbers.")
      .def("spherical_prior", &EstimatorBeliefs::SphericalPrior, py::arg("e_r"),
           "P0 of eq 19 in (r, theta, phi) for e_R = e_r.")
      .def(
          "cartesian_prior",
          [](const EstimatorBeliefs& b, const py::object& relative,
             double e_r) {
            return b.CartesianPrior(Vector3Of(relative, "relative"), e_r);
          },
          py::arg("relative"), py::arg("e_r"),
          "P0 of eq 19 mapped to Cartesian at the relative vector.")
      .def(
          "bearing_sigma",
          [](const EstimatorBeliefs& b, double range) {
            return BearingNoiseSigma(range, b.m0, b.delta,
                                     b.width_of_view_rad());
          },
          py::arg("range"),
          "sigma of each bearing angle at `range` (eq 16-17, the filter's "
          "own m0, delta, w_v).");
  m.def("register_estimator", &RegisterPythonEstimator, py::arg("name"),
        py::arg("description"), py::arg("factory"), py::arg("fields"),
        py::arg("reads"), py::arg("native_components"),
        py::arg("moving") = false);
  m.def("estimators", [] {
    py::list names;
    for (const EstimatorRegistration& e : RegisteredEstimators()) {
      names.append(py::make_tuple(e.name, e.description));
    }
    return names;
  });
  m.def("shared_belief_groups", [] {
    py::list groups;
    for (std::string_view g : kSharedBeliefNames) groups.append(std::string(g));
    return groups;
  });
#ifdef AVOIDLAB_WITH_CONFORMANCE
  m.def(
      "conformance_checks",
      [](const std::string& name, const Config& config, int spd_runs) {
        std::vector<testing_support::ConformanceCheck> checks;
        {
          py::gil_scoped_release release;
          checks = testing_support::RunConformanceChecks(name, config.estimator,
                                                         spd_runs);
        }
        TakePythonFailures();  // the checks' own faults are in their details
        py::list out;
        for (const auto& c : checks) {
          out.append(py::make_tuple(c.name, c.passed, c.detail));
        }
        return out;
      },
      py::arg("name"), py::arg("config"), py::arg("spd_runs"));
#endif
}

}  // namespace avoidlab::python
