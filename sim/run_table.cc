#include "sim/run_table.h"

#include <fmt/format.h>

#include <cmath>

#include "common/fields.h"
#include "sim/metrics/track_metrics_recorder.h"
#include "sim/success_bands.h"

namespace avoidlab {
namespace {

std::string CsvQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// A run that ended in an exception measured nothing: monte_carlo.cc fills
// its quantities with NaN or leaves them 0.
bool Measured(const EpisodeResult& r) {
  return !(r.status == RunStatus::kFailed &&
           r.failure_code == FailureCode::kException);
}

// A quantity of the true trajectory, which every measured run has: written
// as computed, so a nan or inf here really came out of the arithmetic.
std::string Measurement(bool measured, double v) {
  return measured ? FormatReal(v) : std::string();
}

// A quantity of an estimate, which may not exist: NaN marks "does not
// exist" (no re-initialisation after a pre-run, no estimate at the closest
// approach) and is an empty cell. Such a value is never a computed NaN:
// it is computed only from finite estimates (the track bank fails a track
// whose estimate is not finite) and from true ranges far from zero.
std::string EstimateQuantity(bool measured, double v) {
  return measured && !std::isnan(v) ? FormatReal(v) : std::string();
}

}  // namespace

std::string RunsCsvHeader(int obstacles, bool with_metrics) {
  std::string h = "run,status,final_time_s,steps,destination_miss_m";
  for (int i = 1; i <= obstacles; ++i) {
    h += fmt::format(
        ",D{0}_m,D{0}_over_d,t_closest{0}_s,est_err_at_closest{0}_m,"
        "range_err_at_closest{0}_m",
        i);
  }
  for (int i = 1; i <= obstacles; ++i) {
    h += fmt::format(",prerun_range_err_obstacle{}", i);
  }
  h += ",prerun_range_err_destination";
  for (int i = 1; i <= obstacles; ++i) {
    for (int b = 1; b <= kBandCount; ++b)
      h += fmt::format(",S{}_obstacle{}", b, i);
  }
  for (int b = 1; b <= kBandCount; ++b) h += fmt::format(",S{}_all", b);
  h += ",saturated_steps,track_failures,reason,track_failure_reason";
  h += ",failure_code";
  if (with_metrics) {
    for (const std::string& name : RunMetricNames(obstacles)) h += "," + name;
  }
  return h + "\n";
}

std::string RunsCsvRow(const EpisodeResult& r, bool with_metrics) {
  // Empty cells for what does not exist; steps and the counts stay integers
  // (0 in a run that ended in an exception).
  const bool measured = Measured(r);
  std::string row = fmt::format("{},{},{},{},{}", r.run,
                                kRunStatusNames[static_cast<int>(r.status)],
                                Measurement(measured, r.final_time), r.steps,
                                Measurement(measured, r.destination_miss));
  for (const ObstacleOutcome& o : r.obstacles) {
    row += fmt::format(
        ",{},{},{},{},{}", Measurement(measured, o.closest_approach),
        Measurement(measured, o.closest_approach / o.safety_radius),
        Measurement(measured, o.time_of_closest_approach),
        EstimateQuantity(measured, o.estimate_error_at_closest),
        EstimateQuantity(measured, o.range_error_at_closest));
  }
  const std::size_t objects = r.obstacles.size() + 1;
  for (std::size_t j = 0; j < objects; ++j) {
    row += ",";
    if (j < r.prerun_range_error.size())
      row += EstimateQuantity(measured, r.prerun_range_error[j]);
  }
  for (std::size_t i = 0; i < r.obstacles.size(); ++i) {
    for (int b = 1; b <= kBandCount; ++b) {
      row += BandSuccess(r, b, static_cast<int>(i)) ? ",1" : ",0";
    }
  }
  for (int b = 1; b <= kBandCount; ++b)
    row += BandSuccess(r, b, -1) ? ",1" : ",0";
  row += fmt::format(
      ",{},{},{},{}", r.saturated_steps, r.track_failures,
      r.reason.empty() ? "" : CsvQuote(r.reason),
      r.track_failure_reason.empty() ? "" : CsvQuote(r.track_failure_reason));
  row += ",";
  if (r.status == RunStatus::kFailed) {
    row += kFailureCodeNames[static_cast<std::size_t>(r.failure_code)];
  }
  if (with_metrics) {
    // A run without metrics (an exception) writes empty cells.
    const std::size_t columns =
        RunMetricNames(static_cast<int>(r.obstacles.size())).size();
    for (std::size_t c = 0; c < columns; ++c) {
      row += ",";
      if (c < r.metrics.size() && std::isfinite(r.metrics[c].value)) {
        row += FormatReal(r.metrics[c].value);
      }
    }
  }
  return row + "\n";
}

}  // namespace avoidlab
