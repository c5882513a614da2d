#pragma once

// The runner's memory preflight: what a study of a config will hold in
// memory at its peak, estimated before it runs, so a config whose derived
// sizes are legal one by one but whose product does not fit (a smoother
// window of ten million bearings, a hundred million runs with metrics) is
// refused with a message instead of exhausting the machine part-way
// through a study. Config::Validate stays pure; the commands (and each
// tuning candidate) call this with the threads they resolved.

#include <cstdint>
#include <string>

#include "avoidlab/common/status.h"

namespace avoidlab {

struct Config;

struct MemoryEstimate {
  double per_run_bytes = 0.0;  // one episode in flight (tracks, series)
  double results_bytes = 0.0;  // every run's result, held to the end
  double trace_bytes = 0.0;    // `avoidlab run`: the trace held as text
  double total_bytes = 0.0;    // threads x per run + results (+ trace)
  std::string largest_part;    // which keys drive the total
};

// How a config is run: on `threads` workers (resolved, >= 1), `studies`
// studies of it held at once (the variants of a comparison, the untuned
// and tuned validation), with the per-step trace of `run` or not.
struct StudyShape {
  int threads = 1;
  int studies = 1;
  bool with_trace = false;
};

MemoryEstimate EstimateMemory(const Config& config, const StudyShape& shape);

// The bytes a study may use: 80 % of the physical memory, or of the
// control group's limit when that is lower. Read once per process.
double MemoryBudgetBytes();

// Refuses an estimate above `budget_bytes` (bad input), naming the keys
// that drive it.
Status PreflightMemory(const Config& config, const StudyShape& shape,
                       double budget_bytes = MemoryBudgetBytes());

}  // namespace avoidlab
