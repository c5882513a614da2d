// avoidlab._avoidlab: the C++ side of the Python package (python/avoidlab/
// __init__.py is the documented API). It holds a Config, applies settings
// and files with the command line's validation, and runs a Monte Carlo
// study into a directory with the command line's writer, the GIL released.

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "avoidlab/apps/command_line.h"
#include "avoidlab/config/config.h"
#include "avoidlab/config/config_access.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/episode/trace_writer.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/python/python_estimator.h"
#include "avoidlab/python/python_options.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/study/stop_signal.h"
#include "avoidlab/study/study.h"
#include "avoidlab/tuning/tuning_plan.h"
#ifdef AVOIDLAB_WITH_CONFORMANCE
#include "avoidlab/testing/runtime_conformance.h"
#endif

namespace py = pybind11;

namespace avoidlab {
namespace {

// A status that is not ok raises ValueError with its message.
void Check(const Status& s) {
  if (!s.ok()) throw py::value_error(s.reason());
}

// SIGINT while C++ runs (the GIL released, Python cannot take the signal):
// the first one raises this flag, which the study reads before each run,
// as the command line's Ctrl-C does; the caller then raises
// KeyboardInterrupt. Python's own handler is back when the call returns.
std::atomic<bool> g_interrupted{false};
extern "C" void OnInterrupt(int) { g_interrupted.store(true); }

class ScopedInterruptHandler {
 public:
  ScopedInterruptHandler() {
    g_interrupted.store(false);
    struct sigaction action {};
    action.sa_handler = OnInterrupt;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, &previous_);
  }
  ~ScopedInterruptHandler() { sigaction(SIGINT, &previous_, nullptr); }
  ScopedInterruptHandler(const ScopedInterruptHandler&) = delete;
  ScopedInterruptHandler& operator=(const ScopedInterruptHandler&) = delete;

 private:
  struct sigaction previous_ {};
};

py::dict KeyDict(const ConfigKey& k) {
  py::dict d;
  d["key"] = k.key;
  d["type"] = k.type;
  d["value"] = k.default_value;
  d["allowed"] = k.allowed;
  d["unit"] = k.unit;
  d["doc"] = k.doc;
  if (k.tunable) {
    d["search"] = SearchBoundsText(k.tunable->lo, k.tunable->hi,
                                   k.tunable->scale, k.type == "integer");
    d["applies"] = k.applies;
    d["condition"] = k.condition;
  }
  return d;
}

// Runs the study of `config` into `out_dir`: runs.csv, summary.json,
// manifest.json as `avoidlab mc` writes them.
py::dict RunStudyInto(
    const Config& config, const std::string& out_dir, const std::string& label,
    bool quiet, const std::function<void(long long, long long)>& progress) {
  Check(config.Validate());
  StudyRequest request;
  request.config = config;
  request.label = label;
  request.out_dir = out_dir;
  request.quiet = quiet;
  request.invocation = {{"command", "python avoidlab.monte_carlo"}};
  request.stop_requested = [] { return g_interrupted.load(); };
  if (progress) {
    request.on_progress = [&progress](long long done, long long total) {
      py::gil_scoped_acquire gil;
      try {
        progress(done, total);
      } catch (py::error_already_set&) {
        g_interrupted.store(true);  // a raising callback stops the study
      }
    };
  }
  StudyOutcome outcome;
  bool bad_input = false;
  Status s;
  {
    ScopedInterruptHandler interrupt;
    py::gil_scoped_release release;
    s = RunStudy(request, outcome, &bad_input);
  }
  if (!s.ok()) {
    if (bad_input) throw py::value_error(s.reason());
    throw std::runtime_error(s.reason());
  }
  py::dict d;
  d["interrupted"] = outcome.interrupted;
  d["threads"] = outcome.threads;
  d["wall_seconds"] = outcome.wall_seconds;
  d["runs_done"] = static_cast<long long>(outcome.results.size());
  return d;
}

// Redirects file descriptor `fd` into a temporary file while alive;
// Text() gives what was written.
class CapturedOutput {
 public:
  explicit CapturedOutput(int fd) : fd_(fd) {
    std::fflush(nullptr);
    file_ = std::tmpfile();
    saved_ = dup(fd_);
    if (file_ && saved_ >= 0) dup2(fileno(file_), fd_);
  }
  ~CapturedOutput() {
    Restore();
    if (file_) std::fclose(file_);
  }
  CapturedOutput(const CapturedOutput&) = delete;
  CapturedOutput& operator=(const CapturedOutput&) = delete;
  std::string Text() {
    Restore();
    if (!file_) return {};
    std::string text;
    std::rewind(file_);
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, file_)) > 0) {
      text.append(buffer, n);
    }
    return text;
  }

 private:
  void Restore() {
    if (saved_ < 0) return;
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    dup2(saved_, fd_);
    close(saved_);
    saved_ = -1;
  }
  int fd_;
  int saved_ = -1;
  std::FILE* file_ = nullptr;
};

// Runs `avoidlab ARGS...` in this process, the GIL released: (exit
// status, stdout, stderr), the output captured when `capture`. Python's
// SIGINT handler is put back afterwards and the stop flag cleared, so the
// next call starts afresh.
py::tuple RunCommand(const std::vector<std::string>& args, bool capture) {
  std::vector<std::string> owned = {"avoidlab"};
  owned.insert(owned.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  int status = 0;
  std::string out, err;
  {
    ScopedInterruptHandler interrupt;  // restores Python's handler
    py::gil_scoped_release release;
    std::optional<CapturedOutput> out_capture, err_capture;
    if (capture) {
      out_capture.emplace(STDOUT_FILENO);
      err_capture.emplace(STDERR_FILENO);
    }
    status = RunCommandLine(static_cast<int>(owned.size()), argv.data());
    if (capture) {
      out = out_capture->Text();
      err = err_capture->Text();
    }
  }
  SetStopSignalForTesting(0);
  return py::make_tuple(status, out, err);
}

// One episode (`avoidlab run`): its trace as one row-major float64 buffer
// (rows = steps, one column per numeric trace.csv column, empty cells NaN)
// handed to numpy without a copy, the text columns as lists, and the run's
// record as runs.csv text.
py::dict RunOneEpisode(const Config& config, long long run_index) {
  Check(config.Validate());
  if (run_index < 0) throw py::value_error("run_index must be >= 0");
  TraceWriter trace;
  EpisodeResult result;
  {
    py::gil_scoped_release release;
    result =
        RunEpisode(config, static_cast<std::uint64_t>(config.monte_carlo.seed),
                   static_cast<std::uint64_t>(run_index), &trace);
  }
  std::istringstream in(trace.csv());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream cells(line);
    std::string cell;
    while (std::getline(cells, cell, ',')) header.push_back(cell);
  }
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      row.push_back(line.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    row.resize(header.size());
    rows.push_back(std::move(row));
  }
  // A column is numeric when every non-empty cell parses as a number.
  std::vector<bool> numeric(header.size(), true);
  for (const auto& row : rows) {
    for (std::size_t j = 0; j < header.size(); ++j) {
      if (!numeric[j] || row[j].empty()) continue;
      char* end = nullptr;
      std::strtod(row[j].c_str(), &end);
      if (*end != '\0') numeric[j] = false;
    }
  }
  std::vector<std::size_t> numeric_columns;
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (numeric[j]) numeric_columns.push_back(j);
  }
  auto* buffer =
      new std::vector<double>(rows.size() * numeric_columns.size(), NAN);
  py::dict text;
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (numeric[j]) continue;
    py::list column;
    for (const auto& row : rows) column.append(row[j]);
    text[header[j].c_str()] = column;
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    for (std::size_t k = 0; k < numeric_columns.size(); ++k) {
      const std::string& cell = rows[i][numeric_columns[k]];
      if (!cell.empty()) {
        (*buffer)[i * numeric_columns.size() + k] =
            std::strtod(cell.c_str(), nullptr);
      }
    }
  }
  py::capsule owner(
      buffer, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  const auto n = static_cast<py::ssize_t>(numeric_columns.size());
  py::array_t<double> values({static_cast<py::ssize_t>(rows.size()), n},
                             {static_cast<py::ssize_t>(n * sizeof(double)),
                              static_cast<py::ssize_t>(sizeof(double))},
                             buffer->data(), owner);
  py::list names;
  for (std::size_t j : numeric_columns) names.append(header[j]);
  const RunsCsvLayout layout{result.obstacle_count(), false};
  py::dict d;
  d["columns"] = names;
  d["values"] = values;
  d["text"] = text;
  d["trace_csv"] = py::bytes(trace.csv());
  d["runs_csv"] = py::bytes(RunsCsv({result}, layout));
  d["status"] = std::string(kRunStatusNames[static_cast<int>(result.status)]);
  d["reason"] = result.reason;
  return d;
}

// The search space and objective of the config's [tuning] section, as
// `avoidlab tune` plans them: [(key, lo, hi, scale, integer)].
py::list TuningSpace(const Config& config) {
  TuningPlan plan;
  Check(PlanTuning(config, plan));
  py::list out;
  for (const Parameter& p : plan.space.parameters()) {
    out.append(py::make_tuple(
        p.key, p.lo, p.hi,
        std::string(kSearchScaleNames[static_cast<int>(p.scale)]), p.integer));
  }
  return out;
}

// Each run's loss under the config's tuning objective (the objective is
// the mean of these), for runs 0..runs-1 of `seed`; with `search` the
// config plus tuning.search_settings, as the search flies it.
py::array_t<double> ObjectivePerRun(const Config& config, long long runs,
                                    long long seed, int threads, bool search) {
  TuningPlan plan;
  Check(PlanTuning(config, plan));
  if (const std::string batch = plan.objective.BatchTerms(); !batch.empty()) {
    throw py::value_error(
        "tuning.objective: " + batch +
        " are statistics of the whole batch, not means of per-run losses; "
        "per-run losses need an objective without them");
  }
  Config c = search ? plan.search_config : plan.config;
  Check(SetNumber(c, "monte_carlo.runs", static_cast<double>(runs)));
  Check(SetNumber(c, "monte_carlo.seed", static_cast<double>(seed)));
  std::vector<double> losses;
  bool stopped = false;
  {
    ScopedInterruptHandler interrupt;
    py::gil_scoped_release release;
    MonteCarloCallbacks callbacks;
    callbacks.stop_requested = [] { return g_interrupted.load(); };
    const std::vector<EpisodeResult> results =
        RunMonteCarlo(c, threads, callbacks);
    stopped = static_cast<long long>(results.size()) < runs;
    losses = plan.objective.RunLosses(results);
  }
  if (stopped) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  py::array_t<double> out(static_cast<py::ssize_t>(losses.size()));
  std::copy(losses.begin(), losses.end(), out.mutable_data());
  return out;
}

// One declared field (a dict from avoidlab.Real, Integer, Boolean, Text).
python::PythonField FieldOf(const std::string& name, const py::dict& d) {
  using Kind = python::PythonField::Kind;
  python::PythonField f;
  f.name = name;
  const std::string kind = d["kind"].cast<std::string>();
  f.doc = d.contains("doc") ? d["doc"].cast<std::string>() : "";
  f.unit = d.contains("unit") ? d["unit"].cast<std::string>() : "";
  if (d.contains("search") && !d["search"].is_none()) {
    const py::tuple t = d["search"];
    const std::string scale = t[0].cast<std::string>();
    if (scale != "log" && scale != "linear") {
      throw py::value_error(name + ": search scale must be 'log' or 'linear'");
    }
    f.tunable =
        Tunable{t[1].cast<double>(), t[2].cast<double>(),
                scale == "log" ? SearchScale::kLog : SearchScale::kLinear,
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

py::dict OptionsDict(const python::PythonOptions& options) {
  using Kind = python::PythonField::Kind;
  py::dict d;
  for (const python::PythonField& f : options.fields()) {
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
// track; `fields` declares its section [estimator.<name>].
void RegisterPythonEstimator(const std::string& name,
                             const std::string& description,
                             const py::object& factory, const py::dict& fields,
                             const std::vector<std::string>& reads,
                             const NativeComponents& native_components) {
  auto declaration = std::make_shared<python::PythonSectionDeclaration>();
  for (const auto& [key, value] : fields) {
    declaration->fields.push_back(
        FieldOf(key.cast<std::string>(), value.cast<py::dict>()));
  }
  // Kept for the life of the process: the registry outlives the
  // interpreter's objects otherwise.
  auto* held = new py::object(factory);
  EstimatorRegistration e{.name = name,
                          .description = description,
                          .native_components = native_components};
  for (const std::string& group : reads) {
    const auto it = std::find(kSharedBeliefNames.begin(),
                              kSharedBeliefNames.end(), group);
    if (it == kSharedBeliefNames.end()) {
      throw py::value_error(fmt::format(
          "{}: reads: '{}' is not a group of shared beliefs; the groups: {}",
          name, group, fmt::join(kSharedBeliefNames, ", ")));
    }
    e.reads.push_back(
        static_cast<SharedBelief>(it - kSharedBeliefNames.begin()));
  }
  const SectionIdentity identity{&typeid(python::PythonOptions),
                                 declaration.get()};
  if (!declaration->fields.empty()) {
    e.sections.push_back(
        {name, "Options of the Python estimator " + name + ".",
         std::make_shared<python::PythonOptions>(declaration)});
  }
  const bool has_options = !declaration->fields.empty();
  e.make = [name, held, identity, has_options](
               const EstimatorBeliefs& shared,
               const EstimatorSections& own) -> std::unique_ptr<Estimator> {
    py::gil_scoped_acquire gil;
    try {
      py::dict options;
      if (has_options) {
        options = OptionsDict(
            static_cast<const python::PythonOptions&>(own.Find(identity)));
      }
      py::object object = (*held)(shared, options);
      return std::make_unique<python::PythonEstimator>(name, object);
    } catch (std::exception& ex) {
      return std::make_unique<python::PythonEstimator>(name, py::none(),
                                                       ex.what());
    }
  };
  Check(RegisterEstimator(std::move(e)));
}

}  // namespace
}  // namespace avoidlab

PYBIND11_MODULE(_avoidlab, m) {
  using namespace avoidlab;
  m.doc() = "The C++ core of avoidlab; use the avoidlab package.";
  py::class_<Config>(m, "Config")
      .def(py::init<>())
      .def("copy", [](const Config& c) { return Config(c); })
      .def("apply_setting",
           [](Config& c, const std::string& assignment) {
             Check(ApplySetting(assignment, c));
           })
      .def("apply_file",
           [](Config& c, const std::string& path) {
             Check(ApplyTomlFile(path, c));
           })
      .def("apply_text",
           [](Config& c, const std::string& text, const std::string& source) {
             Check(ApplyTomlText(text, source, c));
           })
      .def("validate", [](const Config& c) { Check(c.Validate()); })
      .def("dump", &DumpConfigToml)
      .def("to_json", [](const Config& c) { return ConfigToJson(c).dump(); })
      .def("keys", [](const Config& c) {
        py::list keys;
        for (const ConfigKey& k : ListConfigKeys(c)) keys.append(KeyDict(k));
        return keys;
      });
  m.def("run_study", &RunStudyInto, py::arg("config"), py::arg("out_dir"),
        py::arg("label"), py::arg("quiet"), py::arg("progress"));
  m.def("interrupted", [] { return g_interrupted.load(); });
  m.def("run_command", &RunCommand, py::arg("args"), py::arg("capture"));
  m.def("run_episode", &RunOneEpisode, py::arg("config"), py::arg("run_index"));
  m.def("tuning_space", &TuningSpace, py::arg("config"));
  m.def("objective_per_run", &ObjectivePerRun, py::arg("config"),
        py::arg("runs"), py::arg("seed"), py::arg("threads"),
        py::arg("search"));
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
        py::list out;
        for (const auto& c : checks) {
          out.append(py::make_tuple(c.name, c.passed, c.detail));
        }
        return out;
      },
      py::arg("name"), py::arg("config"), py::arg("spd_runs"));
#endif
  m.def("version", &VersionText);
  py::class_<UavState>(m, "UavState",
                       "The UAV's known state: position, "
                       "velocity (numpy 3-vectors, F_I).")
      .def(py::init<>())
      .def_readwrite("position", &UavState::position)
      .def_readwrite("velocity", &UavState::velocity);
  py::class_<Bearing>(m, "Bearing", "A bearing: azimuth and elevation [rad].")
      .def(py::init<double, double>(), py::arg("azimuth"), py::arg("elevation"))
      .def_readwrite("azimuth", &Bearing::azimuth)
      .def_readwrite("elevation", &Bearing::elevation);
  py::class_<UavMotion>(m, "UavMotion",
                        "One prediction interval: start (UavState), the "
                        "constant acceleration over it, dt [s].")
      .def_readonly("start", &UavMotion::start)
      .def_readonly("acceleration", &UavMotion::acceleration)
      .def_readonly("dt", &UavMotion::dt)
      .def("velocity_at", &UavMotion::VelocityAt);
  py::class_<EstimatorBeliefs>(
      m, "EstimatorBeliefs",
      "The beliefs every estimator is given ([estimator] of the config).")
      .def_readonly("q_range", &EstimatorBeliefs::q_range)
      .def_readonly("q_azimuth", &EstimatorBeliefs::q_azimuth)
      .def_readonly("q_elevation", &EstimatorBeliefs::q_elevation)
      .def_readonly("a1", &EstimatorBeliefs::a1)
      .def_readonly("a2", &EstimatorBeliefs::a2)
      .def_readonly("a3", &EstimatorBeliefs::a3)
      .def_readonly("e_r_fraction", &EstimatorBeliefs::e_r_fraction)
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
      .def("spherical_prior", &EstimatorBeliefs::SphericalPrior,
           "P0 of eq 19 in (r, theta, phi) for e_R = e_r.")
      .def("cartesian_prior", &EstimatorBeliefs::CartesianPrior,
           "P0 of eq 19 mapped to Cartesian at the relative vector.")
      .def(
          "bearing_sigma",
          [](const EstimatorBeliefs& b, double range) {
            return BearingNoiseSigma(range, b.m0, b.delta,
                                     b.width_of_view_rad());
          },
          "sigma of each bearing angle at `range` (eq 16-17, the filter's "
          "own m0, delta, w_v).");
  m.def("register_estimator", &RegisterPythonEstimator, py::arg("name"),
        py::arg("description"), py::arg("factory"), py::arg("fields"),
        py::arg("reads"), py::arg("native_components"));
  m.def("estimators", [] {
    py::list names;
    for (const EstimatorRegistration& e : RegisteredEstimators()) {
      names.append(py::make_tuple(e.name, e.description));
    }
    return names;
  });
}
