// The MPI executor (mpi/mpi_runs.h) against the thread pool, run under
// `mpirun -np N` (tests/CMakeLists.txt): the same results in the order
// given, the callbacks in order, runs that throw reported with their rank,
// a stop decided by rank 0 that returns the finished runs only, and a job
// after a stop that is whole again. Prints ok/FAIL; exit 1 on a failure.

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "avoidlab/episode/estimator_fault_seam.h"
#include "avoidlab/mpi/mpi_runs.h"
#include "avoidlab/record/record_codec.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/study/monte_carlo.h"

namespace avoidlab {
namespace {

const std::set<std::uint64_t> kThrowingRuns = {4, 17};

int failures = 0;
void Check(bool ok, const std::string& what) {
  std::printf("%s %s\n", ok ? "ok  " : "FAIL", what.c_str());
  if (!ok) ++failures;
}

// Everything but the measured CPU and estimator times.
std::string Deterministic(EpisodeResult r) {
  r.run_cpu_seconds = r.estimator_seconds = 0.0;
  std::string bytes;
  EncodeEpisodeResult(r, bytes);
  return bytes;
}

bool Same(const std::vector<EpisodeResult>& a,
          const std::vector<EpisodeResult>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (Deterministic(a[i]) != Deterministic(b[i])) return false;
  }
  return true;
}

// Runs `f` with stderr going to a file; returns what it wrote there.
template <typename F>
std::string CaptureStderr(F f) {
  std::FILE* file = std::tmpfile();
  std::fflush(stderr);
  const int saved = dup(2);
  dup2(fileno(file), 2);
  f();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);
  std::rewind(file);
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, file)) > 0;) {
    text.append(buffer, n);
  }
  std::fclose(file);
  return text;
}

// Rank 0: the executor against the thread pool of this process.
void RunChecks(RunExecutor* executor) {
  Config config;
  config.monte_carlo.runs = 30;
  config.monte_carlo.seed = 21;
  config.scenario.obstacles = 2;
  config.metrics.enabled = true;  // the per-step series go across too

  SetRunExecutor(nullptr);
  const std::vector<EpisodeResult> reference = RunMonteCarlo(config, 2, {});
  SetRunExecutor(executor);
  Check(RunProcessCount() > 1, "the executor is installed");

  std::vector<std::uint64_t> in_order;
  long long done_calls = 0, last_progress = 0;
  MonteCarloCallbacks callbacks;
  callbacks.on_run_done = [&](const EpisodeResult&) { ++done_calls; };
  callbacks.on_run_in_order = [&](EpisodeResult& r) {
    in_order.push_back(r.run);
  };
  callbacks.on_progress = [&](long long n, long long) { last_progress = n; };
  std::vector<EpisodeResult> spread;
  const std::string err =
      CaptureStderr([&] { spread = RunMonteCarlo(config, 1, callbacks); });
  Check(Same(spread, reference),
        "30 runs across ranks are bit-identical to the thread pool");
  bool ordered = in_order.size() == 30;
  for (std::size_t i = 0; ordered && i < in_order.size(); ++i) {
    ordered = in_order[i] == i;
  }
  Check(ordered, "on_run_in_order sees every run once, in run order");
  Check(done_calls == 30 && last_progress == 30,
        "on_run_done and on_progress count every run");
  for (std::uint64_t run : kThrowingRuns) {
    Check(spread.size() == 30 &&
              spread[run].failure_code == FailureCode::kException &&
              spread[run].reason == "exception: injected fault",
          "run " + std::to_string(run) + " that threw is a failed run");
    Check(err.find("run " + std::to_string(run) + " failed on rank ") !=
              std::string::npos,
          "rank 0 names the rank of run " + std::to_string(run));
  }

  // Run indices in a given order come back in that order.
  const std::vector<std::uint64_t> picked = {29, 3, 17, 0, 11};
  const std::vector<EpisodeResult> some =
      RunMonteCarloRuns(config, 1, {}, picked);
  bool as_given = some.size() == picked.size();
  for (std::size_t i = 0; as_given && i < picked.size(); ++i) {
    as_given = Deterministic(some[i]) == Deterministic(reference[picked[i]]);
  }
  Check(as_given, "RunMonteCarloRuns: the runs given, in the order given");

  // A stop after 6 finished runs: only finished runs, in order, unchanged.
  Config longer = config;
  longer.monte_carlo.runs = 200;
  longer.metrics.enabled = false;
  long long finished = 0;
  MonteCarloCallbacks stopping;
  stopping.on_run_done = [&](const EpisodeResult&) { ++finished; };
  stopping.stop_requested = [&] { return finished >= 6; };
  const std::vector<EpisodeResult> stopped = RunMonteCarlo(longer, 1, stopping);
  SetRunExecutor(nullptr);
  const std::vector<EpisodeResult> whole = RunMonteCarlo(longer, 2, {});
  SetRunExecutor(executor);
  bool subset = stopped.size() >= 6 && stopped.size() < 200;
  for (std::size_t i = 0; subset && i < stopped.size(); ++i) {
    subset = (i == 0 || stopped[i - 1].run < stopped[i].run) &&
             RunsCsvRow(stopped[i], {longer.scenario.obstacles, false}) ==
                 RunsCsvRow(whole[stopped[i].run],
                            {longer.scenario.obstacles, false});
  }
  Check(subset, "a stop returns the " + std::to_string(stopped.size()) +
                    " finished runs only, in order, unchanged");

  // The next job after a stop is whole (no message of the stopped job is
  // taken for one of this job).
  Check(Same(RunMonteCarlo(config, 2, {}), reference),
        "the job after a stop is whole and bit-identical");
}

}  // namespace
}  // namespace avoidlab

int main(int argc, char** argv) {
  using namespace avoidlab;
  // On every rank: runs 4 and 17 throw when their first estimator is made.
  SetEstimatorWrapperForTesting([](std::unique_ptr<Estimator> inner,
                                   std::uint64_t run,
                                   int) -> std::unique_ptr<Estimator> {
    if (kThrowingRuns.contains(run)) {
      throw std::runtime_error("injected fault");
    }
    return inner;
  });
  const MpiWorld world = StartMpi(argc, argv);
  if (world.rank > 0) return ServeRuns();
  if (world.size < 2) {
    std::printf("FAIL run this under mpirun -np 2 or more\n");
    return FinishMpi(1);
  }
  RunChecks(CurrentRunExecutor());
  std::printf("%d failure(s) on %d ranks\n", failures, world.size);
  return FinishMpi(failures == 0 ? 0 : 1);
}
