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

Status RunStudy(const StudyRequest& request, StudyOutcome& outcome) {
  const Config& config = request.config;
  const std::string started =
      UtcTimestamp(std::chrono::system_clock::now());
  const auto t0 = std::chrono::steady_clock::now();
  const bool write = !request.out_dir.empty();
  PartialRunsFile partial;
  if (write) {
    if (Status s = EnsureDirectory(request.out_dir); !s.ok()) return s;
    if (Status s = partial.Open(request.out_dir / "runs.partial.csv",
                                RunsCsvHeader(config.scenario.obstacles));
        !s.ok()) {
      return s;
    }
  }
  ProgressLine progress(request.label, request.quiet);
  MonteCarloCallbacks callbacks;
  if (write) {
    callbacks.on_run_done = [&](const EpisodeResult& r) {
      partial.Append(RunsCsvRow(r));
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

  std::string csv = RunsCsvHeader(config.scenario.obstacles);
  for (const EpisodeResult& r : outcome.results) csv += RunsCsvRow(r);
  if (Status s = WriteFileAtomic(request.out_dir / "runs.csv", csv); !s.ok()) {
    return s;
  }
  partial.Remove();
  nlohmann::json summary = SummaryToJson(outcome.summary);
  summary["label"] = request.label;
  summary["wall_seconds"] = outcome.wall_seconds;
  summary["threads"] = outcome.threads;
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
