#pragma once

// Monte Carlo over runs 0..N-1 of a study on a thread pool, or across
// processes through an installed RunExecutor (MPI ranks). Run i draws all
// its randomness from (seed, i), and results are kept in run order, so the
// output is bit-identical for any thread or process count.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/record/run_record.h"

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
std::vector<EpisodeResult> RunMonteCarlo(const Config& config, int threads,
                                         const MonteCarloCallbacks& callbacks,
                                         long long first_run = 0);

// The same for the given run indices only (a resumed study's missing
// runs), in the order given; on_run_in_order follows that order. With a
// stop, the result holds the finished runs only, in that order.
std::vector<EpisodeResult> RunMonteCarloRuns(
    const Config& config, int threads, const MonteCarloCallbacks& callbacks,
    const std::vector<std::uint64_t>& runs);

// 0 = all cores of this process's share of the machine (the cores divided
// by the executor's processes on this node).
int ResolveThreadCount(int requested);
// The workers runs of `config` fly on: ResolveThreadCount(requested), or 1
// when a track flies an estimator registered one_worker (a Python
// estimator: the interpreter's lock serialises its calls, and on more
// threads they only contend for it).
int StudyThreadCount(const Config& config, int requested);
// Why StudyThreadCount is 1 whatever was requested ("py_ekf holds the
// Python interpreter's lock: its runs fly on one worker"), or empty.
std::string OneWorkerReason(const Config& config);

// One run as the Monte Carlo layer runs it: an exception inside the run
// comes back as a failed run (FailureCode::kException), with metrics.enabled
// it carries its track metrics and series, and run_cpu_seconds is set.
EpisodeResult RunMonteCarloEpisode(const Config& config, std::uint64_t run);

// Where RunMonteCarloRuns sends its runs instead of this process's thread
// pool: across the ranks of an MPI job (mpi/mpi_runs.h). Run() has
// RunMonteCarloRuns' contract: results in the order given (the finished
// ones only after a stop) and the callbacks serialised.
class RunExecutor {
 public:
  virtual ~RunExecutor() = default;
  virtual std::vector<EpisodeResult> Run(
      const Config& config, int threads, const MonteCarloCallbacks& callbacks,
      const std::vector<std::uint64_t>& runs) = 0;
  virtual int processes() const = 0;           // ranks in the job
  virtual int processes_per_node() const = 0;  // ranks on this machine
};
// Installs the executor (null: the thread pool again). Not owned.
void SetRunExecutor(RunExecutor* executor);
RunExecutor* CurrentRunExecutor();
// The processes the runs are spread over (1 without an executor).
int RunProcessCount();

}  // namespace avoidlab
