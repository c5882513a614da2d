// The commands of the Python package, run by the library itself with the
// GIL released, their outputs kept in memory (study/output_files.h): each
// returns a StudyCore holding the files the command line would write, byte
// for byte, and the typed results they are made from (the runs, the
// comparison's tables, the trace, the summaries), so nothing is parsed back
// from text.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "avoidlab/cli/command_line.h"
#include "avoidlab/cli/plot_scripts.h"
#include "avoidlab/comparison/compare_tables.h"
#include "avoidlab/comparison/comparison.h"
#include "avoidlab/config/config.h"
#include "avoidlab/config/config_access.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/episode/trace_writer.h"
#include "avoidlab/python/bindings.h"
#include "avoidlab/python/interrupt.h"
#include "avoidlab/python/python_failures.h"
#include "avoidlab/python/python_values.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/study/replay_study.h"
#include "avoidlab/study/reproduction.h"
#include "avoidlab/study/study.h"
#include "avoidlab/tuning/tuning_plan.h"
#include "avoidlab/tuning/tuning_study.h"

namespace py = pybind11;

namespace avoidlab::python {
namespace {

// One set of runs of a command (the study of mc, each study of reproduce,
// each variant of compare, each validation of tune).
struct RunSet {
  std::vector<EpisodeResult> results;
  RunsCsvLayout layout;
};

struct StudyCore {
  std::string command;
  OutputFiles files;
  std::vector<std::pair<std::string, RunSet>> runs;  // in output order
  std::map<std::string, Table> tables;
  std::optional<TraceWriter> trace;
  nlohmann::json summary;
  std::string report;  // report.md; reproduce: tables.txt
  std::string tuned_overlay;
  bool interrupted = false;
  int threads = 1;
  double wall_seconds = 0.0;
  std::string threads_note;
  std::string status, reason;  // one episode
  py::object callback_error = py::none();

  const RunSet& Runs(const std::string& name) const {
    for (const auto& [n, set] : runs) {
      if (n == name) return set;
    }
    throw py::key_error(name);
  }
};

// A failure: bad input is ValueError, anything else RuntimeError.
void Raise(const Status& s, bool bad_input) {
  if (bad_input) throw py::value_error(s.reason());
  throw std::runtime_error(s.reason());
}

// The progress callback: called from a worker thread with the GIL; an
// exception it raises is kept (to propagate as itself) and stops the study.
class ProgressRelay {
 public:
  explicit ProgressRelay(py::object callback)
      : callback_(std::move(callback)) {}
  std::function<void(long long, long long)> Callback() {
    if (callback_.is_none()) return {};
    return [this](long long done, long long total) {
      if (failed_.load()) return;
      py::gil_scoped_acquire gil;
      try {
        callback_(done, total);
      } catch (py::error_already_set& e) {
        error_ = e.value();
        if (e.trace()) PyException_SetTraceback(error_.ptr(), e.trace().ptr());
        failed_.store(true);
      }
    };
  }
  bool failed() const { return failed_.load(); }
  // Stop before the next run: Ctrl-C, or the callback raised.
  std::function<bool()> Stop() {
    return [this] { return InterruptRequested() || failed(); };
  }
  py::object error() const { return error_; }

 private:
  py::object callback_;
  std::atomic<bool> failed_{false};
  py::object error_ = py::none();
};

// The failures of Python estimators in this command, as tracebacks.txt.
void KeepTracebacks(StudyCore& core) {
  const std::vector<PythonFailure> failures = TakePythonFailures();
  if (!failures.empty()) {
    core.files.Put("tracebacks.txt", PythonFailuresText(failures));
  }
}

nlohmann::json Invocation(const std::string& command) {
  return {{"command", "python avoidlab." + command}};
}

// Runs `work(bad_input)` with the GIL released and Ctrl-C caught, keeps the
// tracebacks of the Python estimators that raised meanwhile, then raises a
// failed status (bad input: ValueError, anything else RuntimeError).
template <class Work>
void RunReleased(StudyCore& core, const Work& work) {
  TakePythonFailures();
  bool bad_input = false;
  Status s;
  {
    ScopedInterruptHandler interrupt;
    py::gil_scoped_release release;
    s = work(bad_input);
  }
  KeepTracebacks(core);
  if (!s.ok()) Raise(s, bad_input);
}

StudyCore MonteCarlo(const Config& config, bool quiet, py::object progress) {
  ThrowIfError(config.Validate());
  StudyCore core;
  core.command = "mc";
  ProgressRelay relay(std::move(progress));
  StudyRequest request;
  request.config = config;
  request.label = "mc";
  request.quiet = quiet;
  request.invocation = Invocation("monte_carlo");
  request.stop_requested = relay.Stop();
  request.on_progress = relay.Callback();
  request.memory = &core.files;
  StudyOutcome outcome;
  RunReleased(core, [&](bool& bad_input) {
    return RunStudy(request, outcome, &bad_input);
  });
  core.interrupted = outcome.interrupted;
  core.threads = outcome.threads;
  core.wall_seconds = outcome.wall_seconds;
  core.threads_note = OneWorkerReason(config);
  core.summary = std::move(outcome.summary_json);
  core.runs.emplace_back(
      "", RunSet{std::move(outcome.results),
                 {config.scenario.obstacles, config.metrics.enabled,
                  config.association.enabled()}});
  core.callback_error = relay.error();
  return core;
}

StudyCore Reproduce(const Config& config, const std::vector<int>& tables,
                    bool quiet) {
  ThrowIfError(config.Validate());
  StudyCore core;
  core.command = "reproduce";
  ReproductionRequest request;
  request.base = config;
  request.tables = tables;
  request.memory = &core.files;
  request.quiet = quiet;
  request.invocation = Invocation("reproduce");
  request.stop_requested = InterruptRequested;
  ReproductionOutcome outcome;
  RunReleased(core, [&](bool& bad_input) {
    return RunReproduction(request, outcome, &bad_input);
  });
  core.interrupted = outcome.interrupted;
  core.threads = outcome.threads;
  core.wall_seconds = outcome.wall_seconds;
  core.threads_note = OneWorkerReason(config);
  core.summary = std::move(outcome.summary);
  core.report = std::move(outcome.tables_text);
  for (ReproducedStudy& st : outcome.studies) {
    core.runs.emplace_back(std::string(st.study->id),
                           RunSet{std::move(st.outcome.results),
                                  {st.study->obstacles, config.metrics.enabled,
                                   config.association.enabled()}});
  }
  return core;
}

StudyCore Compare(ComparePlan plan, bool quiet) {
  StudyCore core;
  core.command = "compare";
  ComparisonRequest request;
  request.plan = std::move(plan);
  request.memory = &core.files;
  request.quiet = quiet;
  request.invocation = Invocation("compare");
  request.stop_requested = InterruptRequested;
  ComparisonResult result;
  RunReleased(core, [&](bool& bad_input) {
    return RunComparisonStudy(request, result, &bad_input);
  });
  core.interrupted = result.interrupted;
  if (result.interrupted) return core;
  const CompareOutcome& outcome = result.outcome;
  core.threads = outcome.threads;
  core.wall_seconds = outcome.wall_seconds;
  for (const std::string& note : outcome.one_worker) {
    core.threads_note += (core.threads_note.empty() ? "" : "; ") + note;
  }
  core.summary = std::move(result.summary);
  core.report = std::move(result.report);
  for (Table table : {BandsTable(result.tables), PairedTable(result.tables),
                      GapTable(result.tables), EstimationTable(result.tables),
                      DaaTable(result.tables.daa)}) {
    core.tables.emplace(table.schema().name, std::move(table));
  }
  const int obstacles = request.plan.base.scenario.obstacles;
  for (VariantOutcome& v : result.outcome.variants) {
    core.runs.emplace_back(v.name,
                           RunSet{std::move(v.results), {obstacles, true}});
  }
  return core;
}

StudyCore CompareFile(const std::string& path,
                      const std::vector<std::string>& settings, bool quiet) {
  ComparePlan plan;
  ThrowIfError(CheckConfigFile(path));
  ThrowIfError(LoadComparePlan(
      path,
      [&settings](Config& c) {
        for (const std::string& s : settings) {
          if (Status st = ApplySetting(s, c); !st.ok()) return st;
        }
        return Status::Ok();
      },
      plan));
  return Compare(std::move(plan), quiet);
}

StudyCore CompareConfig(const Config& config, bool quiet) {
  ComparePlan plan;
  ThrowIfError(MakeComparePlan(config, "avoidlab.Config", plan));
  return Compare(std::move(plan), quiet);
}

StudyCore Tune(const Config& config, bool quiet) {
  StudyCore core;
  core.command = "tune";
  TuneRequest request;
  ThrowIfError(PlanTuning(config, request.plan));
  request.memory = &core.files;
  request.invocation = Invocation("tune");
  TuneCallbacks& cb = request.callbacks;
  if (!quiet) {
    cb.on_message = [](const std::string& m) {
      py::gil_scoped_acquire gil;
      py::print("tune:", m,
                py::arg("file") = py::module_::import("sys").attr("stderr"));
    };
    cb.on_evaluation = [](const EvaluationRecord& r, const SearchProgress& p) {
      py::gil_scoped_acquire gil;
      py::print(py::str("tune: {}/{} objective {:.4f} | best {:.4f} (#{})")
                    .format(p.evaluation, p.budget, r.objective,
                            p.best->objective, p.best->index),
                py::arg("file") = py::module_::import("sys").attr("stderr"));
    };
  }
  cb.stop_requested = InterruptRequested;
  const int obstacles = config.scenario.obstacles;
  TuneOutcome outcome;
  RunReleased(core, [&](bool& bad_input) {
    TuningStudy study(std::move(request));
    Status s = study.Prepare(bad_input);
    return s.ok() ? study.Run(outcome) : s;
  });
  core.interrupted = outcome.interrupted;
  core.threads = StudyThreadCount(config, config.monte_carlo.threads);
  core.threads_note = OneWorkerReason(config);
  core.summary = std::move(outcome.summary);
  core.report = std::move(outcome.report);
  core.tuned_overlay = std::move(outcome.tuned_overlay);
  for (auto& [name, results] : outcome.validation_runs) {
    core.runs.emplace_back(name,
                           RunSet{std::move(results), {obstacles, false}});
  }
  return core;
}

StudyCore Replay(const std::string& log, std::optional<Config> config,
                 const std::vector<std::string>& settings, double range_guess) {
  StudyCore core;
  core.command = "replay";
  ReplayInput input;
  ThrowIfError(PrepareReplay(
      log,
      [&](const Config& start, Config& resolved) {
        resolved = config ? *config : start;
        for (const std::string& s : settings) {
          if (Status st = ApplySetting(s, resolved); !st.ok()) return st;
        }
        return resolved.Validate();
      },
      range_guess, input));
  StudyDirectory dir(&core.files, OutputKind::kReplay);
  ReplayOutcome outcome;
  RunReleased(core, [&](bool&) {
    return RunReplayStudy(input, dir, Invocation("replay"), InterruptRequested,
                          outcome);
  });
  core.interrupted = outcome.interrupted;
  core.status = kRunStatusNames[static_cast<int>(outcome.result.status)];
  core.reason = outcome.result.reason;
  core.runs.emplace_back(
      "", RunSet{{std::move(outcome.result)},
                 {input.config.scenario.obstacles, /*with_metrics=*/true}});
  core.trace = std::move(outcome.trace);
  return core;
}

// One episode (`avoidlab run`): trace.csv and runs.csv in the files, the
// trace typed.
StudyCore RunOneEpisode(const Config& config, long long run_index) {
  ThrowIfError(config.Validate());
  if (run_index < 0) throw py::value_error("run_index must be >= 0");
  StudyCore core;
  core.command = "run";
  core.trace.emplace();
  EpisodeResult result;
  TakePythonFailures();
  {
    py::gil_scoped_release release;
    result =
        RunEpisode(config, static_cast<std::uint64_t>(config.monte_carlo.seed),
                   static_cast<std::uint64_t>(run_index), &*core.trace);
  }
  KeepTracebacks(core);
  const RunsCsvLayout layout{result.obstacle_count(), false};
  core.files.Put("trace.csv", core.trace->csv());
  core.files.Put("runs.csv", RunsCsv({result}, layout));
  core.status = kRunStatusNames[static_cast<int>(result.status)];
  core.reason = result.reason;
  core.runs.emplace_back("", RunSet{{std::move(result)}, layout});
  return core;
}

// Each run's loss under the config's tuning objective (the objective is
// the mean of these), for runs 0..runs-1 of `seed`; with `search` the
// config plus tuning.search_settings, as the search flies it.
py::array_t<double> ObjectivePerRun(const Config& config, long long runs,
                                    long long seed, int threads, bool search) {
  TuningPlan plan;
  ThrowIfError(PlanTuning(config, plan));
  if (const std::string batch = plan.objective.BatchTerms(); !batch.empty()) {
    throw py::value_error(
        "tuning.objective: " + batch +
        " are statistics of the whole batch, not means of per-run losses; "
        "per-run losses need an objective without them");
  }
  Config c = search ? plan.search_config : plan.config;
  ThrowIfError(SetNumber(c, "monte_carlo.runs", static_cast<double>(runs)));
  ThrowIfError(SetNumber(c, "monte_carlo.seed", static_cast<double>(seed)));
  std::vector<double> losses;
  bool stopped = false;
  {
    ScopedInterruptHandler interrupt;
    py::gil_scoped_release release;
    MonteCarloCallbacks callbacks;
    callbacks.stop_requested = InterruptRequested;
    const std::vector<EpisodeResult> results =
        RunMonteCarlo(c, threads, callbacks);
    stopped = static_cast<long long>(results.size()) < runs;
    losses = plan.objective.RunLosses(results);
  }
  TakePythonFailures();
  if (stopped) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  py::array_t<double> out(static_cast<py::ssize_t>(losses.size()));
  std::copy(losses.begin(), losses.end(), out.mutable_data());
  return out;
}

}  // namespace

void BindStudies(py::module_& m) {
  py::class_<StudyCore>(m, "StudyCore",
                        "A command's output in memory (use the avoidlab "
                        "package's result classes).")
      .def_readonly("command", &StudyCore::command)
      .def_readonly("interrupted", &StudyCore::interrupted)
      .def_readonly("threads", &StudyCore::threads)
      .def_readonly("wall_seconds", &StudyCore::wall_seconds)
      .def_readonly("threads_note", &StudyCore::threads_note)
      .def_readonly("report", &StudyCore::report)
      .def_readonly("tuned_overlay", &StudyCore::tuned_overlay)
      .def_readonly("status", &StudyCore::status)
      .def_readonly("reason", &StudyCore::reason)
      .def_readonly("callback_error", &StudyCore::callback_error)
      .def("files",
           [](const StudyCore& c) {
             py::dict d;
             for (const auto& [name, content] : c.files.files()) {
               d[py::str(name)] = py::bytes(content);
             }
             return d;
           })
      .def("write",
           [](const StudyCore& c, const std::string& dir) {
             ThrowIfError(c.files.Write(dir));
           })
      .def("summary",
           [](const StudyCore& c) { return JsonToPython(c.summary); })
      .def("run_sets",
           [](const StudyCore& c) {
             py::list names;
             for (const auto& [name, set] : c.runs) names.append(name);
             return names;
           })
      .def(
          "runs",
          [](const StudyCore& c, const std::string& name) {
            const RunSet& set = c.Runs(name);
            return TableToPython(RunsTable(set.results, set.layout));
          },
          py::arg("name"))
      .def(
          "timing",
          [](const StudyCore& c, const std::string& name) {
            return TableToPython(TimingTable(c.Runs(name).results));
          },
          py::arg("name"))
      .def(
          "table",
          [](const StudyCore& c, const std::string& name) {
            const auto it = c.tables.find(name);
            if (it == c.tables.end()) throw py::key_error(name);
            return TableToPython(it->second);
          },
          py::arg("name"))
      .def("journal",
           [](const StudyCore& c) {
             py::list records;
             const auto it = c.files.files().find("journal.jsonl");
             if (it == c.files.files().end()) return records;
             std::size_t start = 0;
             const std::string& text = it->second;
             while (start < text.size()) {
               const std::size_t end = text.find('\n', start);
               records.append(JsonToPython(
                   nlohmann::json::parse(text.substr(start, end - start))));
               if (end == std::string::npos) break;
               start = end + 1;
             }
             return records;
           })
      .def("has_trace", [](const StudyCore& c) { return c.trace.has_value(); })
      .def("trace_columns",
           [](const StudyCore& c) {
             py::list numeric, text;
             for (const TableColumn& column :
                  c.trace->table().schema().columns) {
               (column.type == CellType::kText ? text : numeric)
                   .append(column.name);
             }
             return py::make_tuple(numeric, text);
           })
      .def("trace_values",
           [](py::object self) {
             const StudyCore& c = self.cast<const StudyCore&>();
             const Table& table = c.trace->table();
             const auto steps = static_cast<py::ssize_t>(table.rows());
             const auto cols =
                 static_cast<py::ssize_t>(table.numeric_columns().size());
             // A view of the core's buffer, kept alive by the core.
             return py::array_t<double>(
                 {steps, cols},
                 {cols * static_cast<py::ssize_t>(sizeof(double)),
                  static_cast<py::ssize_t>(sizeof(double))},
                 table.numbers().data(), self);
           })
      .def("trace_texts", [](const StudyCore& c) {
        py::list texts;
        for (const auto& column : c.trace->table().texts()) {
          texts.append(py::cast(column));
        }
        return texts;
      });
  m.def("monte_carlo", &MonteCarlo, py::arg("config"), py::arg("quiet"),
        py::arg("progress"));
  m.def("reproduce", &Reproduce, py::arg("config"), py::arg("tables"),
        py::arg("quiet"));
  m.def("compare_file", &CompareFile, py::arg("path"), py::arg("settings"),
        py::arg("quiet"));
  m.def("compare_config", &CompareConfig, py::arg("config"), py::arg("quiet"));
  m.def("tune", &Tune, py::arg("config"), py::arg("quiet"));
  m.def("replay", &Replay, py::arg("log"), py::arg("config"),
        py::arg("settings"), py::arg("range_guess"));
  m.def("run_episode", &RunOneEpisode, py::arg("config"), py::arg("run_index"));
  m.def("objective_per_run", &ObjectivePerRun, py::arg("config"),
        py::arg("runs"), py::arg("seed"), py::arg("threads"),
        py::arg("search"));
  m.def("version", &VersionText);
  m.def("set_package_data_directory", &SetPackageDataDirectory,
        py::arg("directory"));
  m.def(
      "run_plot_script",
      [](const std::string& script, const std::vector<std::string>& args) {
        py::gil_scoped_release release;
        RunPlotScript(script, args);
      },
      py::arg("script"), py::arg("arguments"));
}

}  // namespace avoidlab::python
