#include "sim/study.h"

#include <fmt/format.h>

#include <chrono>

#include "sim/config_io.h"
#include "sim/monte_carlo.h"
#include "sim/output_files.h"
#include "sim/progress_line.h"
#include "sim/run_table.h"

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
  m["threads"] = threads;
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

std::string TimingCsv(const std::vector<EpisodeResult>& results) {
  std::string csv =
      "run,run_cpu_s,estimator_s,track_steps,estimator_us_per_track_step\n";
  for (const EpisodeResult& r : results) {
    const double per_step =
        r.track_steps > 0 ? 1e6 * r.estimator_seconds / r.track_steps : 0.0;
    csv += fmt::format("{},{:.6f},{:.6f},{},{:.4f}\n", r.run, r.run_cpu_seconds,
                       r.estimator_seconds, r.track_steps, per_step);
  }
  return csv;
}

Status RunStudy(const StudyRequest& request, StudyOutcome& outcome) {
  const Config& config = request.config;
  const std::string started = UtcTimestamp(std::chrono::system_clock::now());
  const auto t0 = std::chrono::steady_clock::now();
  const bool write = !request.out_dir.empty();
  const bool metrics = config.metrics.enabled;
  outcome.aggregate.reset();
  if (metrics) outcome.aggregate.emplace(config.scenario.obstacles + 1, config);
  PartialRunsFile partial;
  if (write) {
    if (Status s = EnsureDirectory(request.out_dir); !s.ok()) return s;
    if (Status s =
            partial.Open(request.out_dir / "runs.partial.csv",
                         RunsCsvHeader(config.scenario.obstacles, metrics));
        !s.ok()) {
      return s;
    }
  }
  ProgressLine progress(request.label, request.quiet);
  MonteCarloCallbacks callbacks;
  if (write) {
    callbacks.on_run_done = [&](const EpisodeResult& r) {
      partial.Append(RunsCsvRow(r, metrics));
    };
  }
  if (metrics) {
    callbacks.on_run_in_order = [&](EpisodeResult& r) {
      if (r.series) outcome.aggregate->Add(*r.series);
      r.series.reset();  // memory does not grow with runs x steps
    };
  }
  callbacks.on_progress = [&](long long done, long long total) {
    progress.Update(done, total);
  };
  outcome.threads = ResolveThreadCount(config.monte_carlo.threads);
  outcome.results = RunMonteCarlo(config, outcome.threads, callbacks);
  outcome.summary = Summarize(outcome.results);
  outcome.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0)
          .count();
  if (!write) return Status::Ok();

  std::string csv = RunsCsvHeader(config.scenario.obstacles, metrics);
  for (const EpisodeResult& r : outcome.results) csv += RunsCsvRow(r, metrics);
  if (Status s = WriteFileAtomic(request.out_dir / "runs.csv", csv); !s.ok()) {
    return s;
  }
  if (metrics) {
    const int stride = std::max(
        1, static_cast<int>(std::lround(kSeriesTimeStride / config.sim.dt)));
    for (const bool by_tgo : {false, true}) {
      const std::string series =
          SeriesCsvHeader(by_tgo) +
          SeriesCsvRows(request.label, *outcome.aggregate, by_tgo, stride);
      if (Status s = WriteFileAtomic(
              request.out_dir / (by_tgo ? "series_tgo.csv" : "series_time.csv"),
              series);
          !s.ok()) {
        return s;
      }
    }
    if (Status s = WriteFileAtomic(request.out_dir / "timing.csv",
                                   TimingCsv(outcome.results));
        !s.ok()) {
      return s;
    }
  }
  partial.Remove();
  nlohmann::json summary = SummaryToJson(outcome.summary);
  summary["label"] = request.label;
  summary["wall_seconds"] = outcome.wall_seconds;
  summary["threads"] = outcome.threads;
  if (metrics) summary["consistency"] = ConsistencyToJson(*outcome.aggregate);
  if (Status s = WriteFileAtomic(request.out_dir / "summary.json",
                                 summary.dump(2) + "\n");
      !s.ok()) {
    return s;
  }
  const nlohmann::json manifest = MakeManifest(
      config, request.invocation, outcome.threads, started,
      UtcTimestamp(std::chrono::system_clock::now()), outcome.wall_seconds);
  return WriteFileAtomic(request.out_dir / "manifest.json",
                         manifest.dump(2) + "\n");
}

}  // namespace avoidlab
