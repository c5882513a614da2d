#pragma once

// Monte Carlo over runs 0..N-1 of a study on a thread pool. Run i draws all
// its randomness from (seed, i), and results are kept in run order, so the
// output is bit-identical for any thread count.

#include <cstdint>
#include <functional>
#include <vector>

#include "sim/config.h"
#include "sim/episode.h"

namespace avoidlab {

struct MonteCarloCallbacks {
  // Called (serialised) as each run completes, in completion order.
  std::function<void(const EpisodeResult&)> on_run_done;
  // Called (serialised) for each run in run-index order, as soon as every
  // earlier run is done: for aggregates whose sums must not depend on the
  // thread count. It may release the result's per-step series.
  std::function<void(EpisodeResult&)> on_run_in_order;
  // Called (serialised) with runs done so far and the total.
  std::function<void(long long done, long long total)> on_progress;
  // Read before each run starts: once true, no new run starts, the runs in
  // flight finish, and only the finished runs come back (Ctrl-C, SIGTERM,
  // a failed write of the partial file).
  std::function<bool()> stop_requested;
};

// Runs config.monte_carlo.runs episodes on `threads` workers (0 = all
// cores), from run index `first_run` on. An exception inside one run marks
// that run as failed. With metrics.enabled every run carries its track
// metrics (EpisodeResult::metrics, ::series).
// `bound_prior`: see TrackMetricsRecorder (null: the config's own beliefs).
std::vector<EpisodeResult> RunMonteCarlo(
    const Config& config, int threads, const MonteCarloCallbacks& callbacks,
    long long first_run = 0, const EstimatorOptions* bound_prior = nullptr);

// The same for the given run indices only (a resumed study's missing
// runs), in the order given; on_run_in_order follows that order. With a
// stop, the result holds the finished runs only, in that order.
std::vector<EpisodeResult> RunMonteCarloRuns(
    const Config& config, int threads, const MonteCarloCallbacks& callbacks,
    const std::vector<std::uint64_t>& runs,
    const EstimatorOptions* bound_prior = nullptr);

int ResolveThreadCount(int requested);

}  // namespace avoidlab
