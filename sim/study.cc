#include "sim/study.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "record/runs_csv.h"
#include "sim/config_io.h"
#include "sim/monte_carlo.h"
#include "sim/output_files.h"
#include "sim/progress_line.h"
#include "sim/stop_signal.h"

namespace avoidlab {

nlohmann::json MakeManifest(const Config& config,
                            const nlohmann::json& invocation, int threads,
                            const std::string& started,
                            const std::string& finished, double wall_seconds) {
  nlohmann::json m;
  m["tool"] = "avoidlab";
  m["invocation"] = invocation;
  m["build"] = BuildAndHostInfo();
  m["seed"] = config.monte_carlo.seed;
  m["runs"] = config.monte_carlo.runs;
  m["threads"] = threads;                                     // per process
  if (RunProcessCount() > 1) m["ranks"] = RunProcessCount();  // MPI
  m["started_utc"] = started;
  m["finished_utc"] = finished;
  m["wall_seconds"] = wall_seconds;
  m["random_streams"] =
      "run i draws every random number from counter-based streams keyed by "
      "(seed, i, purpose, object, step): results do not depend on threads";
  m["config"] = ConfigToJson(config);
  m["config_toml"] = DumpConfigToml(config);
  return m;
}

int SeriesTimeStride(double dt) {
  // Bounded before the cast: dt is validated but may be tiny.
  const double steps = std::round(kSeriesTimeStride / dt);
  return steps < 1.0
             ? 1
             : static_cast<int>(std::min<double>(steps, kMaxStepsPerRun));
}

std::vector<std::string> StudyOutputEntries() {
  return {
      "manifest.json",   "runs.csv",       "runs.partial.csv", "summary.json",
      "series_time.csv", "series_tgo.csv", "timing.csv",       "plots"};
}

namespace {

// The first key (dotted path) whose value differs between two config
// JSON objects; empty when they agree.
std::string FirstDifference(const nlohmann::json& a, const nlohmann::json& b,
                            const std::string& prefix, std::string& was,
                            std::string& now) {
  if (a.is_object() && b.is_object()) {
    for (const auto& [key, value] : b.items()) {
      const std::string path = prefix.empty() ? key : prefix + "." + key;
      if (path == "monte_carlo.threads") continue;  // results do not depend
      if (!a.contains(key)) {
        was = "absent";
        now = value.dump();
        return path;
      }
      const std::string d = FirstDifference(a[key], value, path, was, now);
      if (!d.empty()) return d;
    }
    for (const auto& [key, value] : a.items()) {
      if (!b.contains(key)) {
        was = value.dump();
        now = "absent";
        return prefix.empty() ? key : prefix + "." + key;
      }
    }
    return "";
  }
  if (a == b) return "";
  was = a.dump();
  now = b.dump();
  return prefix;
}

Status ReadWholeFile(const std::filesystem::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(fmt::format("cannot read {}", path.string()));
  std::stringstream buffer;
  buffer << in.rdbuf();
  text = buffer.str();
  return Status::Ok();
}

// What --resume finds in `dir`: nothing (start afresh), the finished runs
// of a partial file, or a complete runs.csv. Refuses a study of another
// config or another build, naming the first difference.
Status LoadResumeState(const std::filesystem::path& dir, const Config& config,
                       RunsCsvRows& rows, bool& complete) {
  complete = false;
  rows = RunsCsvRows{};
  std::string text;
  if (!ReadWholeFile(dir / "manifest.json", text).ok()) {
    if (std::filesystem::exists(dir / "runs.partial.csv")) {
      return Status::Error(fmt::format(
          "--resume {}: runs.partial.csv has no manifest.json beside it, so "
          "its config cannot be checked",
          dir.string()));
    }
    return Status::Ok();  // nothing was started there
  }
  const nlohmann::json manifest = nlohmann::json::parse(text, nullptr, false);
  if (!manifest.is_object() || !manifest.contains("config") ||
      !manifest.contains("build")) {
    return Status::Error(fmt::format(
        "--resume {}: manifest.json is not an avoidlab study manifest",
        dir.string()));
  }
  const nlohmann::json build = BuildAndHostInfo();
  for (const char* key : {"version", "git", "build_type"}) {
    if (manifest["build"].value(key, "") != build.value(key, "")) {
      return Status::Error(fmt::format(
          "--resume {}: the study was run by another build: build.{} was {}, "
          "this binary has {}",
          dir.string(), key, manifest["build"].value(key, ""),
          build.value(key, "")));
    }
  }
  std::string was, now;
  const std::string key =
      FirstDifference(manifest["config"], ConfigToJson(config), "", was, now);
  if (!key.empty()) {
    return Status::Error(fmt::format(
        "--resume {}: the study was run with another config: {} was {}, now "
        "{} (give the same --config, --overlay, --set and --runs/--seed)",
        dir.string(), key, was, now));
  }
  complete = manifest.value("status", "complete") == "complete";
  const std::filesystem::path file =
      dir / (complete ? "runs.csv" : "runs.partial.csv");
  if (!ReadWholeFile(file, text).ok()) {
    if (complete) {
      return Status::Error(fmt::format(
          "--resume {}: the manifest says complete but runs.csv is missing",
          dir.string()));
    }
    return Status::Ok();  // stopped before the first row
  }
  return ReadRunsCsv(text, file.string(), {config.scenario.obstacles, false},
                     config.monte_carlo.runs, rows);
}

}  // namespace

Status RunStudy(const StudyRequest& request, StudyOutcome& outcome,
                bool* bad_input) {
  const Config& config = request.config;
  const std::string started = UtcTimestamp(std::chrono::system_clock::now());
  const auto t0 = std::chrono::steady_clock::now();
  const bool write = !request.out_dir.empty();
  const bool metrics = config.metrics.enabled;
  const std::filesystem::path& dir = request.out_dir;
  if (bad_input) *bad_input = false;
  auto refuse = [&](Status s) {
    if (bad_input) *bad_input = true;
    return s;
  };
  outcome = StudyOutcome{};
  outcome.threads = ResolveThreadCount(config.monte_carlo.threads);
  if (metrics) outcome.aggregate.emplace(config.scenario.obstacles + 1, config);
  const RunsCsvLayout layout{config.scenario.obstacles, metrics};
  const std::string header = RunsCsvHeader(layout);

  // Resume: the runs already done, their rows kept byte for byte.
  RunsCsvRows done;
  bool already_complete = false;
  if (request.resume && write) {
    if (metrics) {
      return refuse(Status::Error(fmt::format(
          "--resume {}: a study with metrics.enabled cannot be resumed (its "
          "per-step aggregates are not kept in runs.partial.csv); run it "
          "again",
          dir.string())));
    }
    if (Status s = LoadResumeState(dir, config, done, already_complete);
        !s.ok()) {
      return refuse(s);
    }
  }
  outcome.resumed_runs = static_cast<long long>(done.rows.size());

  auto manifest_with = [&](const std::string& status, long long completed) {
    nlohmann::json m = MakeManifest(
        config, request.invocation, outcome.threads, started,
        UtcTimestamp(std::chrono::system_clock::now()),
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
            .count());
    m["status"] = status;
    m["runs_completed"] = completed;
    if (outcome.resumed_runs > 0) m["runs_resumed"] = outcome.resumed_runs;
    return m.dump(2) + "\n";
  };

  PartialRunsFile partial;
  if (write && !already_complete) {
    if (Status s = EnsureDirectory(dir); !s.ok()) return s;
    // First the manifest, so a killed study is recognised (and resumed).
    if (Status s =
            WriteFileAtomic(dir / "manifest.json", manifest_with("running", 0));
        !s.ok()) {
      return s;
    }
    const Status opened =
        request.resume && std::filesystem::exists(dir / "runs.partial.csv") &&
                done.whole_bytes > 0
            ? partial.OpenForAppend(dir / "runs.partial.csv", done.whole_bytes)
            : partial.Open(dir / "runs.partial.csv", header);
    if (!opened.ok()) return opened;
  }

  std::vector<std::uint64_t> missing;
  for (long long i = 0; i < config.monte_carlo.runs; ++i) {
    if (!done.rows.contains(i))
      missing.push_back(static_cast<std::uint64_t>(i));
  }
  ProgressLine progress(request.label, request.quiet);
  std::mutex write_mutex;  // on_run_done is serialised; the flag is read
  std::atomic<bool> write_failed{false};
  Status write_error;
  MonteCarloCallbacks callbacks;
  if (write) {
    callbacks.on_run_done = [&](const EpisodeResult& r) {
      if (write_failed.load()) return;
      if (Status s = partial.Append(RunsCsvRow(r, layout)); !s.ok()) {
        std::lock_guard<std::mutex> lock(write_mutex);
        write_error = s;
        write_failed = true;
      }
    };
  }
  if (metrics) {
    callbacks.on_run_in_order = [&](EpisodeResult& r) {
      if (r.series) outcome.aggregate->Add(*r.series);
      r.series.reset();  // memory does not grow with runs x steps
    };
  }
  const long long resumed = outcome.resumed_runs;
  callbacks.on_progress = [&](long long n, long long) {
    progress.Update(resumed + n, config.monte_carlo.runs);
  };
  const std::function<bool()> stop = request.stop_requested
                                         ? request.stop_requested
                                         : std::function<bool()>(StopRequested);
  callbacks.stop_requested = [&] { return write_failed.load() || stop(); };
  std::vector<EpisodeResult> fresh =
      missing.empty()
          ? std::vector<EpisodeResult>{}
          : RunMonteCarloRuns(config, outcome.threads, callbacks, missing);
  partial.Close();
  if (write_failed.load()) {
    std::lock_guard<std::mutex> lock(write_mutex);
    return Status::Error(write_error.reason() +
                         " (the study stopped there; whole rows are kept in "
                         "runs.partial.csv: free space, then --resume)");
  }

  // Every run done so far, in run order.
  std::map<long long, std::string> rows;
  for (auto& [run, row] : done.rows) {
    rows.emplace(run, row.first);
    outcome.results.push_back(std::move(row.second));
  }
  for (EpisodeResult& r : fresh) {
    rows.emplace(static_cast<long long>(r.run), RunsCsvRow(r, layout));
    outcome.results.push_back(std::move(r));
  }
  std::sort(outcome.results.begin(), outcome.results.end(),
            [](const EpisodeResult& a, const EpisodeResult& b) {
              return a.run < b.run;
            });
  const auto completed = static_cast<long long>(outcome.results.size());
  outcome.interrupted = completed < config.monte_carlo.runs;
  outcome.summary = Summarize(outcome.results);
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  if (!write) return Status::Ok();

  nlohmann::json summary = SummaryToJson(outcome.summary);
  summary["label"] = request.label;
  summary["wall_seconds"] = outcome.wall_seconds;
  summary["threads"] = outcome.threads;
  summary["status"] = outcome.interrupted ? "interrupted" : "complete";
  if (outcome.interrupted) {
    summary["runs_planned"] = config.monte_carlo.runs;
    summary["note"] =
        "Interrupted: these numbers cover the finished runs only (runs.csv "
        "is not written; runs.partial.csv holds them). Continue with "
        "--resume.";
    StagedFiles files;
    Status s = files.Stage(dir / "summary.json", summary.dump(2) + "\n");
    if (s.ok()) {
      s = files.Stage(dir / "manifest.json",
                      manifest_with("interrupted", completed));
    }
    return s.ok() ? files.Commit() : s;
  }
  if (metrics && outcome.resumed_runs == 0) {
    summary["consistency"] = ConsistencyToJson(*outcome.aggregate);
  }
  if (already_complete && outcome.resumed_runs == config.monte_carlo.runs) {
    return Status::Ok();  // nothing left to do: the files are in place
  }

  std::string csv = header;
  for (const auto& [run, row] : rows) csv += row;
  StagedFiles files;
  Status s = files.Stage(dir / "runs.csv", csv);
  if (s.ok() && metrics) {
    const int stride = SeriesTimeStride(config.sim.dt);
    for (const bool by_tgo : {false, true}) {
      if (!s.ok()) break;
      s = files.Stage(
          dir / (by_tgo ? "series_tgo.csv" : "series_time.csv"),
          SeriesCsvHeader(by_tgo) +
              SeriesCsvRows(request.label, *outcome.aggregate, by_tgo, stride));
    }
    if (s.ok()) s = files.Stage(dir / "timing.csv", TimingCsv(outcome.results));
  }
  if (s.ok()) s = files.Stage(dir / "summary.json", summary.dump(2) + "\n");
  if (s.ok()) {
    s = files.Stage(dir / "manifest.json",
                    manifest_with("complete", completed));
  }
  if (s.ok()) s = files.Commit();
  if (!s.ok()) return s;
  partial.Remove();
  return Status::Ok();
}

}  // namespace avoidlab
