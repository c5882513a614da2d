#pragma once

// Monte Carlo over runs 0..N-1 of a study on a thread pool. Run i draws all
// its randomness from (seed, i), and results are kept in run order, so the
// output is bit-identical for any thread count.

#include <functional>
#include <vector>

#include "sim/config.h"
#include "sim/episode.h"

namespace avoidlab {

struct MonteCarloCallbacks {
  // Called (serialised) as each run completes, in completion order.
  std::function<void(const EpisodeResult&)> on_run_done;
  // Called (serialised) with runs done so far and the total.
  std::function<void(long long done, long long total)> on_progress;
};

// Runs config.monte_carlo.runs episodes on `threads` workers (0 = all
// cores). An exception inside one run marks that run as failed.
std::vector<EpisodeResult> RunMonteCarlo(const Config& config, int threads,
                                         const MonteCarloCallbacks& callbacks);

int ResolveThreadCount(int requested);

}  // namespace avoidlab
