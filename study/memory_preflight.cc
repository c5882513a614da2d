#include "avoidlab/study/memory_preflight.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>

#include "avoidlab/config/config.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/record/run_record.h"

namespace avoidlab {
namespace {

// Measured on `avoidlab run` flights of 40-800 s (peak resident size
// against the number of bearings or steps), rounded up; vectors that grow
// by doubling may hold twice what they use, hence the factors of 2.
constexpr double kTraceBytesPerStep = 256.0;
constexpr double kTraceBytesPerObjectStep = 384.0;
constexpr double kResultBytes = 512.0;  // status, reasons, rows
constexpr double kResultBytesPerObstacle = 64.0;

std::string Gigabytes(double bytes) {
  return fmt::format("{:.1f} GB", bytes / 1e9);
}

}  // namespace

MemoryEstimate EstimateMemory(const Config& config, const StudyShape& shape) {
  const int studies = shape.studies;
  const bool with_trace = shape.with_trace;
  MemoryEstimate m;
  const int obstacles = config.scenario.obstacles;
  const int objects = obstacles + 1;
  const double steps = config.sim.time_limit / config.sim.dt + 1.0;
  const double bearings = steps / std::max(1, config.CameraPeriodSteps());

  // What the estimators hold (their registrations' TrackMemory); the largest
  // track names its setting in the message.
  double estimators = 0.0;
  double largest_track = 0.0;
  std::string largest_track_text;
  for (int j = 0; j < objects; ++j) {
    const std::string& name = j == obstacles ? config.estimator.destination
                                             : config.estimator.obstacles;
    const EstimatorRegistration* e = FindEstimator(name);
    if (!e || !e->memory) continue;
    const TrackMemory t =
        e->memory(config.estimator.sections.Only(e->sections));
    // A bounded buffer is allocated in full when the track starts; fixed
    // bytes (allocated once, at their size) are not doubled.
    const double held = t.bearings_held > 0.0 ? t.bearings_held : bearings;
    const double per_bearing = 2.0 * held * t.bytes_per_bearing;
    const double bytes = per_bearing + t.fixed_bytes;
    estimators += bytes;
    if (bytes > largest_track) {
      largest_track = bytes;
      largest_track_text =
          per_bearing >= t.fixed_bytes
              ? fmt::format(
                    "{} track holding {:.3g} bearings ({}, sim.time_limit / "
                    "sim.dt = {:.3g} steps)",
                    name, held, t.setting, steps - 1.0)
              : fmt::format("{} track holding {} ({})", name,
                            Gigabytes(t.fixed_bytes), t.setting);
    }
  }
  const double smoother = estimators;
  const double series = config.metrics.enabled
                            ? 2.0 * objects * steps * sizeof(TrackSample)
                            : 0.0;
  m.per_run_bytes = smoother + series;

  // Per object its track outcome (the metrics included), and with metrics
  // one (r_hat - r) / r per time-to-go bin kept for the bins' quantiles.
  const double tgo_bins =
      std::ceil(config.metrics.tgo_max / config.metrics.tgo_bin);
  const double metrics =
      objects * static_cast<double>(sizeof(TrackOutcome)) +
      (config.metrics.enabled ? objects * tgo_bins * sizeof(double) : 0.0);
  m.results_bytes =
      static_cast<double>(studies) *
      static_cast<double>(config.monte_carlo.runs) *
      (kResultBytes + obstacles * kResultBytesPerObstacle + metrics);
  if (with_trace) {
    m.trace_bytes =
        2.0 * steps * (kTraceBytesPerStep + objects * kTraceBytesPerObjectStep);
  }
  const int threads = std::max(1, shape.threads);
  const double in_flight =
      std::min<double>(threads, config.monte_carlo.runs) * m.per_run_bytes;
  m.total_bytes = in_flight + m.results_bytes + m.trace_bytes;

  if (m.trace_bytes >= std::max(in_flight, m.results_bytes)) {
    m.largest_part = fmt::format(
        "the per-step trace of sim.time_limit / sim.dt = {:.3g} steps",
        steps - 1.0);
  } else if (m.results_bytes >= in_flight) {
    m.largest_part =
        fmt::format("the results of monte_carlo.runs = {} runs{}{}",
                    config.monte_carlo.runs,
                    studies > 1 ? fmt::format(" x {} variants", studies) : "",
                    config.metrics.enabled ? " with metrics" : "");
  } else if (smoother >= series) {
    m.largest_part =
        fmt::format("the estimators' tracks (the largest: a {}) on {} threads",
                    largest_track_text, threads);
  } else {
    m.largest_part = fmt::format(
        "the per-step metric series of sim.time_limit / sim.dt = {:.3g} "
        "steps x {} tracks (metrics.enabled) on {} threads",
        steps - 1.0, objects, threads);
  }
  return m;
}

namespace {

double ReadMemoryBudget() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  double physical = pages > 0 && page > 0
                        ? static_cast<double>(pages) * static_cast<double>(page)
                        : 4e9;
  // cgroup v2: "max" or a byte count.
  std::ifstream limit("/sys/fs/cgroup/memory.max");
  std::string text;
  if (limit >> text && text != "max") {
    char* end = nullptr;
    const double bytes = std::strtod(text.c_str(), &end);
    if (end && *end == '\0' && bytes > 0.0)
      physical = std::min(physical, bytes);
  }
  return 0.8 * physical;
}

}  // namespace

double MemoryBudgetBytes() {
  static const double budget = ReadMemoryBudget();
  return budget;
}

Status PreflightMemory(const Config& config, const StudyShape& shape,
                       double budget) {
  const MemoryEstimate m = EstimateMemory(config, shape);
  if (m.total_bytes <= budget) return Status::Ok();
  return Status::Error(fmt::format(
      "this config needs about {} of memory, more than the {} this machine "
      "allows a study (80 % of its memory); the largest part is {}",
      Gigabytes(m.total_bytes), Gigabytes(budget), m.largest_part));
}

}  // namespace avoidlab
