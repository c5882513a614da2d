#include "avoidlab/study/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <exception>
#include <mutex>
#include <thread>

#include "avoidlab/episode/episode.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/metrics/track_metrics_recorder.h"

namespace avoidlab {
namespace {

// CPU time of the calling thread (the run's own cost, whatever else runs).
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

RunExecutor* g_executor = nullptr;

}  // namespace

void SetRunExecutor(RunExecutor* executor) { g_executor = executor; }

RunExecutor* CurrentRunExecutor() { return g_executor; }

int RunProcessCount() { return g_executor ? g_executor->processes() : 1; }

int ResolveThreadCount(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  const int per_node = g_executor ? g_executor->processes_per_node() : 1;
  return std::max(1, (hw == 0 ? 1 : static_cast<int>(hw)) / per_node);
}

std::string OneWorkerReason(const Config& config) {
  for (const std::string* name :
       {&config.estimator.obstacles, &config.estimator.destination}) {
    const EstimatorRegistration* e = FindEstimator(*name);
    if (e && e->one_worker) {
      return *name +
             " cannot fly on several threads at once (a Python estimator "
             "holds the interpreter's lock): its runs fly on one worker";
    }
  }
  return "";
}

int StudyThreadCount(const Config& config, int requested) {
  return OneWorkerReason(config).empty() ? ResolveThreadCount(requested) : 1;
}

EpisodeResult RunMonteCarloEpisode(const Config& config, std::uint64_t run) {
  const auto seed = static_cast<std::uint64_t>(config.monte_carlo.seed);
  EpisodeResult result;
  const double cpu_start = ThreadCpuSeconds();
  try {
    if (config.metrics.enabled) {
      TrackMetricsRecorder recorder(config);
      result = RunEpisode(config, seed, run, &recorder);
      recorder.StoreMetrics(result);
      result.series = std::make_shared<RunSeries>(recorder.TakeSeries());
    } else {
      result = RunEpisode(config, seed, run);
    }
  } catch (const std::exception& e) {
    result = UnmeasuredRun(
        run, config.scenario.obstacles, config.scenario.safety_radius,
        config.metrics.enabled, std::string("exception: ") + e.what());
  }
  result.run_cpu_seconds = ThreadCpuSeconds() - cpu_start;
  return result;
}

std::vector<EpisodeResult> RunMonteCarlo(const Config& config, int threads,
                                         const MonteCarloCallbacks& callbacks,
                                         long long first_run) {
  std::vector<std::uint64_t> indices(
      static_cast<std::size_t>(config.monte_carlo.runs));
  for (std::size_t i = 0; i < indices.size(); ++i) {
    indices[i] = static_cast<std::uint64_t>(first_run) + i;
  }
  return RunMonteCarloRuns(config, threads, callbacks, indices);
}

std::vector<EpisodeResult> RunMonteCarloRuns(
    const Config& config, int threads, const MonteCarloCallbacks& callbacks,
    const std::vector<std::uint64_t>& indices) {
  if (g_executor) {
    return g_executor->Run(config, threads, callbacks, indices);
  }
  const auto runs = static_cast<long long>(indices.size());
  std::vector<EpisodeResult> results(indices.size());
  std::vector<char> finished(indices.size(), 0);
  std::atomic<long long> next{0};
  std::atomic<bool> stopped{false};
  std::mutex mutex;
  long long done = 0;
  long long next_in_order = 0;
  auto stop = [&] {
    if (stopped.load()) return true;
    if (callbacks.stop_requested && callbacks.stop_requested()) {
      stopped = true;
    }
    return stopped.load();
  };

  auto worker = [&] {
    for (long long i = next++; i < runs && !stop(); i = next++) {
      const auto run = indices[static_cast<std::size_t>(i)];
      results[i] = RunMonteCarloEpisode(config, run);
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      finished[static_cast<std::size_t>(i)] = 1;
      if (callbacks.on_run_done) callbacks.on_run_done(results[i]);
      while (next_in_order < runs &&
             finished[static_cast<std::size_t>(next_in_order)]) {
        if (callbacks.on_run_in_order) {
          callbacks.on_run_in_order(results[next_in_order]);
        }
        ++next_in_order;
      }
      if (callbacks.on_progress) callbacks.on_progress(done, runs);
    }
  };
  const int n = std::max(
      1, std::min<int>(StudyThreadCount(config, threads),
                       static_cast<int>(std::min<long long>(runs, 1 << 20))));
  std::vector<std::jthread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  pool.clear();  // joins
  if (stopped.load()) {
    std::vector<EpisodeResult> kept;
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (finished[i]) kept.push_back(std::move(results[i]));
    }
    return kept;
  }
  return results;
}

}  // namespace avoidlab
