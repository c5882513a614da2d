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
  if (with_metrics) {
    h += ",failure_code";
    for (const std::string& name : RunMetricNames(obstacles)) h += "," + name;
  }
  return h + "\n";
}

std::string RunsCsvRow(const EpisodeResult& r, bool with_metrics) {
  std::string row = fmt::format(
      "{},{},{},{},{}", r.run, kRunStatusNames[static_cast<int>(r.status)],
      FormatReal(r.final_time), r.steps, FormatReal(r.destination_miss));
  for (const ObstacleOutcome& o : r.obstacles) {
    row += fmt::format(",{},{},{},{},{}", FormatReal(o.closest_approach),
                       FormatReal(o.closest_approach / o.safety_radius),
                       FormatReal(o.time_of_closest_approach),
                       FormatReal(o.estimate_error_at_closest),
                       FormatReal(o.range_error_at_closest));
  }
  const std::size_t objects = r.obstacles.size() + 1;
  for (std::size_t j = 0; j < objects; ++j) {
    row += ",";
    if (j < r.prerun_range_error.size())
      row += FormatReal(r.prerun_range_error[j]);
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
  if (with_metrics) {
    row += ",";
    if (r.status == RunStatus::kFailed) {
      row += kFailureCodeNames[static_cast<std::size_t>(r.failure_code)];
    }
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
