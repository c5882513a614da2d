#include "avoidlab/study/study.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <map>
#include <mutex>

#include "avoidlab/metrics/series_table.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/manifest.h"
#include "avoidlab/study/memory_preflight.h"
#include "avoidlab/study/monte_carlo.h"
#include "avoidlab/study/progress_line.h"
#include "avoidlab/study/stop_signal.h"
#include "avoidlab/study/study_directory.h"

namespace avoidlab {

int SeriesTimeStride(double dt) {
  // Bounded before the cast: dt is validated but may be tiny.
  const double steps = std::round(kSeriesTimeStride / dt);
  return steps < 1.0
             ? 1
             : static_cast<int>(std::min<double>(steps, kMaxStepsPerRun));
}

Status RunStudy(const StudyRequest& request, StudyOutcome& outcome,
                bool* bad_input) {
  const Config& config = request.config;
  const bool metrics = config.metrics.enabled;
  if (bad_input) *bad_input = false;
  auto refuse = [&](Status s) {
    if (bad_input) *bad_input = true;
    return s;
  };
  outcome = StudyOutcome{};
  outcome.threads = StudyThreadCount(config, config.monte_carlo.threads);
  if (Status s = PreflightMemory(config, {outcome.threads}); !s.ok()) {
    return refuse(s);
  }
  Manifest manifest(config, request.invocation);
  StudyDirectory dir =
      request.memory ? StudyDirectory(request.memory, OutputKind::kMc,
                                      request.out_dir.empty()
                                          ? std::string()
                                          : request.out_dir.string() + "/")
      : request.out_dir.empty()
          ? StudyDirectory()
          : StudyDirectory(request.out_dir, OutputKind::kMc);
  if (metrics) outcome.aggregate.emplace(config.scenario.obstacles + 1, config);
  const RunsCsvLayout layout{config.scenario.obstacles, metrics,
                             config.association.enabled()};

  // Resume: the runs already done, their rows kept byte for byte.
  ResumeState resumed;
  if (request.resume && dir.writes()) {
    if (metrics) {
      return refuse(Status::Error(fmt::format(
          "--resume {}: a study with metrics.enabled cannot be resumed (its "
          "per-step aggregates are not kept in runs.partial.csv); run it "
          "again",
          dir.path().string())));
    }
    if (Status s = dir.LoadResume(config, layout, resumed); !s.ok()) {
      return refuse(s);
    }
  }
  RunsCsvRows& done = resumed.done;
  outcome.resumed_runs = static_cast<long long>(done.rows.size());
  auto progress_of = [&](long long completed) {
    manifest.extra()["runs_completed"] = completed;
    if (outcome.resumed_runs > 0) {
      manifest.extra()["runs_resumed"] = outcome.resumed_runs;
    }
  };

  if (dir.writes() && !resumed.complete) {
    // First the manifest, so a killed study is recognised (and resumed).
    progress_of(0);
    if (Status s = dir.WriteManifest(manifest, "running", outcome.threads);
        !s.ok()) {
      return s;
    }
    if (Status s =
            dir.OpenPartialRuns(layout, request.resume ? done.whole_bytes : 0);
        !s.ok()) {
      return s;
    }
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
  // Every run's row, formatted once: streamed to runs.partial.csv as the
  // run finishes and kept for runs.csv; resumed rows byte for byte.
  std::map<long long, std::string> rows;
  for (const auto& [run, row] : done.rows) rows.emplace(run, row.first);
  MonteCarloCallbacks callbacks;
  if (dir.writes()) {
    callbacks.on_run_done = [&](const EpisodeResult& r) {
      std::string row = RunsCsvRow(r, layout);
      if (!write_failed.load()) {
        if (Status s = dir.AppendPartialRow(row); !s.ok()) {
          std::lock_guard<std::mutex> lock(write_mutex);
          write_error = s;
          write_failed = true;
        }
      }
      rows.emplace(static_cast<long long>(r.run), std::move(row));
    };
  }
  if (metrics) {
    callbacks.on_run_in_order = [&](EpisodeResult& r) {
      if (r.series) outcome.aggregate->Add(*r.series);
      r.series.reset();  // memory does not grow with runs x steps
    };
  }
  const long long already = outcome.resumed_runs;
  callbacks.on_progress = [&](long long n, long long) {
    progress.Update(already + n, config.monte_carlo.runs);
    if (request.on_progress) {
      request.on_progress(already + n, config.monte_carlo.runs);
    }
  };
  const std::function<bool()> stop = request.stop_requested
                                         ? request.stop_requested
                                         : std::function<bool()>(StopRequested);
  callbacks.stop_requested = [&] { return write_failed.load() || stop(); };
  std::vector<EpisodeResult> fresh =
      missing.empty()
          ? std::vector<EpisodeResult>{}
          : RunMonteCarloRuns(config, outcome.threads, callbacks, missing);
  dir.ClosePartialRuns();
  if (write_failed.load()) {
    std::lock_guard<std::mutex> lock(write_mutex);
    return Status::Error(write_error.reason() +
                         " (the study stopped there; whole rows are kept in "
                         "runs.partial.csv: free space, then --resume)");
  }

  // Every run done so far, in run order.
  for (auto& [run, row] : done.rows) {
    outcome.results.push_back(std::move(row.second));
  }
  for (EpisodeResult& r : fresh) outcome.results.push_back(std::move(r));
  std::sort(outcome.results.begin(), outcome.results.end(),
            [](const EpisodeResult& a, const EpisodeResult& b) {
              return a.run < b.run;
            });
  const auto completed = static_cast<long long>(outcome.results.size());
  outcome.interrupted = completed < config.monte_carlo.runs;
  outcome.summary = Summarize(outcome.results);
  outcome.wall_seconds = manifest.elapsed_seconds();
  if (!dir.writes()) return Status::Ok();

  nlohmann::json summary = SummaryToJson(outcome.summary);
  summary["label"] = request.label;
  summary["wall_seconds"] = outcome.wall_seconds;
  summary["threads"] = outcome.threads;
  if (const std::string why = OneWorkerReason(config); !why.empty()) {
    summary["threads_note"] = why;
  }
  summary["status"] = outcome.interrupted ? "interrupted" : "complete";
  progress_of(completed);
  if (outcome.interrupted) {
    summary["runs_planned"] = config.monte_carlo.runs;
    summary["note"] =
        "Interrupted: these numbers cover the finished runs only (runs.csv "
        "is not written; runs.partial.csv holds them). Continue with "
        "--resume.";
    outcome.summary_json = summary;
    Status s = dir.Stage("summary.json", summary.dump(2) + "\n");
    if (s.ok()) s = dir.StageManifest(manifest, "interrupted", outcome.threads);
    return s.ok() ? dir.Commit() : s;  // runs.partial.csv stays
  }
  if (metrics && outcome.resumed_runs == 0) {
    summary["consistency"] = ConsistencyToJson(*outcome.aggregate);
  }
  outcome.summary_json = summary;
  if (resumed.complete && outcome.resumed_runs == config.monte_carlo.runs) {
    return Status::Ok();  // nothing left to do: the files are in place
  }

  std::string csv = RunsCsvHeader(layout);
  for (const auto& [run, row] : rows) csv += row;
  Status s = dir.Stage("runs.csv", csv);
  if (s.ok() && metrics) {
    const int stride = SeriesTimeStride(config.sim.dt);
    for (const bool by_tgo : {false, true}) {
      if (!s.ok()) break;
      Table series(SeriesSchema(by_tgo));
      AppendSeriesRows(series, request.label, *outcome.aggregate, by_tgo,
                       stride);
      s = dir.Stage(series.schema().file, TableCsv(series));
    }
    if (s.ok()) s = dir.Stage("timing.csv", TimingCsv(outcome.results));
  }
  if (s.ok()) s = dir.Stage("summary.json", summary.dump(2) + "\n");
  if (s.ok()) s = dir.StageManifest(manifest, "complete", outcome.threads);
  if (s.ok()) s = dir.Commit();
  if (s.ok()) dir.RemovePartialRuns();
  return s;
}

}  // namespace avoidlab
