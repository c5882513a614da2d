#include "sim/monte_carlo.h"

#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

namespace avoidlab {

int ResolveThreadCount(int requested) {
  if (requested > 0) return requested;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw == 0 ? 1 : static_cast<int>(hw);
}

std::vector<EpisodeResult> RunMonteCarlo(const Config& config, int threads,
                                         const MonteCarloCallbacks& callbacks) {
  const long long runs = config.monte_carlo.runs;
  const auto seed = static_cast<std::uint64_t>(config.monte_carlo.seed);
  std::vector<EpisodeResult> results(runs);
  std::atomic<long long> next{0};
  std::mutex mutex;
  long long done = 0;

  auto worker = [&] {
    for (long long i = next++; i < runs; i = next++) {
      EpisodeResult result;
      try {
        result = RunEpisode(config, seed, static_cast<std::uint64_t>(i));
      } catch (const std::exception& e) {
        result = EpisodeResult{};
        result.run = static_cast<std::uint64_t>(i);
        result.status = RunStatus::kFailed;
        result.reason = std::string("exception: ") + e.what();
        result.obstacles.resize(config.scenario.obstacles);
        for (ObstacleOutcome& o : result.obstacles) {
          o.safety_radius = config.scenario.safety_radius;
          o.closest_approach = std::nan("");
        }
        result.destination_miss = std::nan("");
        result.prerun_range_error.assign(config.scenario.obstacles + 1,
                                         std::nan(""));
      }
      results[i] = std::move(result);
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (callbacks.on_run_done) callbacks.on_run_done(results[i]);
      if (callbacks.on_progress) callbacks.on_progress(done, runs);
    }
  };
  const int n = std::max(1, std::min<int>(ResolveThreadCount(threads),
                                          static_cast<int>(std::min<long long>(
                                              runs, 1 << 20))));
  std::vector<std::jthread> pool;
  for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  worker();
  pool.clear();  // joins
  return results;
}

}  // namespace avoidlab
