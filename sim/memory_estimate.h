#pragma once

// What a config will hold in memory at its peak, estimated before running,
// so a config whose derived sizes are legal one by one but whose product
// does not fit (a smoother window of ten million bearings, a hundred
// million runs with metrics) is refused with a message instead of
// exhausting the machine part-way through a study.

#include <cstdint>
#include <string>

#include "common/status.h"

namespace avoidlab {

struct Config;

struct MemoryEstimate {
  double per_run_bytes = 0.0;   // one episode in flight (tracks, series)
  double results_bytes = 0.0;   // every run's result, held to the end
  double trace_bytes = 0.0;     // `avoidlab run`: the trace held as text
  double total_bytes = 0.0;     // threads x per run + results (+ trace)
  std::string largest_part;     // which keys drive the total
};

// `studies`: how many studies of this config are held at once (the
// variants of a comparison); `with_trace`: the per-step trace of `run`.
MemoryEstimate EstimateMemory(const Config& config, int studies = 1,
                              bool with_trace = false);

// The bytes a study may use: 80 % of the physical memory, or of the
// control group's limit when that is lower.
double MemoryBudgetBytes();

// Refuses an estimate above the budget, naming the keys that drive it.
Status CheckMemory(const Config& config, int studies = 1,
                   bool with_trace = false);

}  // namespace avoidlab
