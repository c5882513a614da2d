#pragma once

// How long each benchmark runs, in one place. With AVOIDLAB_BENCHMARK_SMOKE
// set in the environment (the ctest `benchmarks.smoke`), every benchmark
// runs one iteration, once: ctest checks that the suite runs and computes
// its counters, never its speed. Use with Benchmark::Apply.

#include <benchmark/benchmark.h>

#include <cstdlib>

namespace avoidlab::bench {

inline bool SmokeRun() {
  static const bool smoke = std::getenv("AVOIDLAB_BENCHMARK_SMOKE") != nullptr;
  return smoke;
}

// Google Benchmark's own iteration count.
inline void DefaultBudget(benchmark::internal::Benchmark* b) {
  if (SmokeRun()) b->Iterations(1);
}
// At least 0.2 s, or 1 s, per measurement.
inline void Budget200ms(benchmark::internal::Benchmark* b) {
  if (SmokeRun()) {
    b->Iterations(1);
  } else {
    b->MinTime(0.2);
  }
}
inline void Budget1s(benchmark::internal::Benchmark* b) {
  if (SmokeRun()) {
    b->Iterations(1);
  } else {
    b->MinTime(1.0);
  }
}
// Five measurements of at least 0.2 s each; the median is the figure.
inline void Budget5x200ms(benchmark::internal::Benchmark* b) {
  if (SmokeRun()) {
    b->Iterations(1);
  } else {
    b->Repetitions(5)->ReportAggregatesOnly(true)->MinTime(0.2);
  }
}

}  // namespace avoidlab::bench
