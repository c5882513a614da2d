// (c) One guidance step (collision cones, aiming point, DGG, saturation);
// (d) one closed-loop episode with the default Config (and with each
// propagator) and Monte Carlo throughput on 1 thread.

#include <benchmark/benchmark.h>

#include <array>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/guidance/guidance.h"
#include "avoidlab/study/monte_carlo.h"
#include "benchmarks/benchmark_budget.h"

namespace avoidlab::bench {
namespace {

void BM_GuidanceStep(benchmark::State& state) {
  Guidance guidance{GuidanceOptions()};
  guidance.Reset(2);
  UavState uav;
  uav.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  // Two obstacles near the straight path: the first is critical.
  const std::array<ObstacleBelief, 2> obstacles = {
      ObstacleBelief{Eigen::Vector3d(200.0, 3.0, -2.0), 10.0},
      ObstacleBelief{Eigen::Vector3d(320.0, -4.0, 1.0), 10.0}};
  const Eigen::Vector3d destination(500.0, 0.0, 0.0);
  for (auto _ : state) {
    GuidanceDecision d = guidance.Step(uav, obstacles, destination);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_GuidanceStep)->Apply(DefaultBudget);

// One episode of the default study (seed 1), a different run index per
// iteration; `steps` is the mean number of 0.02 s steps per episode and
// `failed_fraction` the share of runs that ended in a track failure.
void BM_Episode(benchmark::State& state, int propagator) {
  Config config;
  if (propagator >= 0) {
    config.estimator.propagator = static_cast<PropagatorKind>(propagator);
  }
  std::uint64_t run = 0;
  double steps = 0.0;
  long long failed = 0;
  for (auto _ : state) {
    const EpisodeResult r = RunEpisode(config, 1, run++);
    steps += static_cast<double>(r.steps);
    failed += r.status == RunStatus::kFailed;
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps"] = steps / static_cast<double>(state.iterations());
  state.counters["failed_fraction"] =
      static_cast<double>(failed) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_Episode, default_config, -1)
    ->Unit(benchmark::kMillisecond)
    ->Apply(DefaultBudget);
BENCHMARK_CAPTURE(BM_Episode, rk4, static_cast<int>(PropagatorKind::kRk4))
    ->Unit(benchmark::kMillisecond)
    ->Apply(DefaultBudget);
BENCHMARK_CAPTURE(BM_Episode, cvode, static_cast<int>(PropagatorKind::kCvode))
    ->Unit(benchmark::kMillisecond)
    ->Apply(DefaultBudget);
BENCHMARK_CAPTURE(BM_Episode, discrete,
                  static_cast<int>(PropagatorKind::kDiscrete))
    ->Unit(benchmark::kMillisecond)
    ->Apply(DefaultBudget);

// Monte Carlo of 16 runs of the default study on 1 thread.
void BM_MonteCarloThroughput(benchmark::State& state) {
  Config config;
  config.monte_carlo.runs = 16;
  long long runs = 0;
  for (auto _ : state) {
    const std::vector<EpisodeResult> results =
        RunMonteCarlo(config, 1, MonteCarloCallbacks{});
    runs += static_cast<long long>(results.size());
    benchmark::DoNotOptimize(results);
  }
  state.counters["runs_per_s"] = benchmark::Counter(
      static_cast<double>(runs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarloThroughput)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Apply(Budget1s);

}  // namespace
}  // namespace avoidlab::bench
