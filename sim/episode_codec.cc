#include "sim/episode_codec.h"

#include <cstdint>
#include <cstring>
#include <memory>
#include <type_traits>

#include "common/byte_stream.h"

namespace avoidlab {
namespace {

// Bump when the layout changes; a decoder refuses another version.
constexpr std::uint32_t kFormatVersion = 1;

// A new field in these structs must be added to the codec (and its test).
static_assert(sizeof(ObstacleOutcome) == 5 * sizeof(double));
static_assert(sizeof(TrackSample) == 19 * sizeof(double));  // 18 + the bool

using Writer = ByteWriter;
using Reader = ByteReader;

void PutSample(Writer& w, const TrackSample& s) {
  w.Put(s.t);
  w.Put(static_cast<std::uint8_t>(s.closed_loop));
  for (double v :
       {s.error, s.error_los, s.error_cross, s.nees_inertial, s.nees_native,
        s.nis, s.reported_sigma, s.crlb_trace, s.crlb_range_variance,
        s.sigma_ratio[0], s.sigma_ratio[1], s.sigma_ratio[2], s.range_error,
        s.range_error_rel, s.range_by_updates, s.range_prediction_excess,
        s.range_by_reinitialization}) {
    w.Put(v);
  }
}

bool GetSample(Reader& r, TrackSample& s) {
  std::uint8_t closed_loop = 0;
  if (!r.Get(s.t) || !r.Get(closed_loop) || closed_loop > 1) return false;
  s.closed_loop = closed_loop != 0;
  for (double* v : {&s.error, &s.error_los, &s.error_cross, &s.nees_inertial,
                    &s.nees_native, &s.nis, &s.reported_sigma, &s.crlb_trace,
                    &s.crlb_range_variance, &s.sigma_ratio[0],
                    &s.sigma_ratio[1], &s.sigma_ratio[2], &s.range_error,
                    &s.range_error_rel, &s.range_by_updates,
                    &s.range_prediction_excess, &s.range_by_reinitialization}) {
    if (!r.Get(*v)) return false;
  }
  return true;
}

// The encoded size of one sample.
constexpr std::size_t kSampleBytes = 18 * sizeof(double) + 1;

}  // namespace

void EncodeEpisodeResult(const EpisodeResult& result, std::string& out) {
  Writer w(out);
  w.Put(kFormatVersion);
  w.Put(result.run);
  w.Put(static_cast<std::int32_t>(result.status));
  w.Text(result.reason);
  w.Put(static_cast<std::int32_t>(result.failure_code));
  w.Put(result.final_time);
  w.Put(static_cast<std::int64_t>(result.steps));
  w.Size(result.obstacles.size());
  for (const ObstacleOutcome& o : result.obstacles) {
    w.Put(o.safety_radius);
    w.Put(o.closest_approach);
    w.Put(o.time_of_closest_approach);
    w.Put(o.estimate_error_at_closest);
    w.Put(o.range_error_at_closest);
  }
  w.Put(result.destination_miss);
  w.Size(result.prerun_range_error.size());
  for (double v : result.prerun_range_error) w.Put(v);
  w.Put(static_cast<std::int64_t>(result.saturated_steps));
  w.Put(static_cast<std::int32_t>(result.track_failures));
  w.Text(result.track_failure_reason);
  w.Put(result.arrival_time);
  w.Size(result.metrics.size());
  for (const NamedValue& m : result.metrics) {
    w.Text(m.name);
    w.Put(m.value);
  }
  w.Put(static_cast<std::uint8_t>(result.series != nullptr));
  if (result.series) {
    w.Size(result.series->samples.size());
    for (const std::vector<TrackSample>& track : result.series->samples) {
      w.Size(track.size());
      for (const TrackSample& s : track) PutSample(w, s);
    }
    w.Size(result.series->reference_time.size());
    for (double v : result.series->reference_time) w.Put(v);
  }
  w.Put(result.run_cpu_seconds);
  w.Put(result.estimator_seconds);
  w.Put(static_cast<std::int64_t>(result.track_steps));
}

bool DecodeEpisodeResult(std::string_view& in, EpisodeResult& result) {
  Reader r(in);
  result = EpisodeResult{};
  std::uint32_t version = 0;
  std::int32_t status = 0, failure_code = 0, track_failures = 0;
  std::int64_t steps = 0, saturated = 0, track_steps = 0;
  std::size_t n = 0;
  if (!r.Get(version) || version != kFormatVersion || !r.Get(result.run) ||
      !r.Get(status) || status < 0 ||
      status >= static_cast<std::int32_t>(kRunStatusNames.size()) ||
      !r.Text(result.reason) || !r.Get(failure_code) || failure_code < 0 ||
      failure_code >= static_cast<std::int32_t>(kFailureCodeNames.size()) ||
      !r.Get(result.final_time) || !r.Get(steps) ||
      !r.Size(n, 5 * sizeof(double))) {
    return false;
  }
  result.status = static_cast<RunStatus>(status);
  result.failure_code = static_cast<FailureCode>(failure_code);
  result.steps = steps;
  result.obstacles.resize(n);
  for (ObstacleOutcome& o : result.obstacles) {
    if (!r.Get(o.safety_radius) || !r.Get(o.closest_approach) ||
        !r.Get(o.time_of_closest_approach) ||
        !r.Get(o.estimate_error_at_closest) ||
        !r.Get(o.range_error_at_closest)) {
      return false;
    }
  }
  if (!r.Get(result.destination_miss) || !r.Size(n, sizeof(double))) {
    return false;
  }
  result.prerun_range_error.resize(n);
  for (double& v : result.prerun_range_error) {
    if (!r.Get(v)) return false;
  }
  if (!r.Get(saturated) || !r.Get(track_failures) ||
      !r.Text(result.track_failure_reason) || !r.Get(result.arrival_time) ||
      !r.Size(n, sizeof(std::uint64_t) + sizeof(double))) {
    return false;
  }
  result.saturated_steps = saturated;
  result.track_failures = track_failures;
  result.metrics.resize(n);
  for (NamedValue& m : result.metrics) {
    if (!r.Text(m.name) || !r.Get(m.value)) return false;
  }
  std::uint8_t has_series = 0;
  if (!r.Get(has_series) || has_series > 1) return false;
  if (has_series) {
    auto series = std::make_shared<RunSeries>();
    if (!r.Size(n, sizeof(std::uint64_t))) return false;
    series->samples.resize(n);
    for (std::vector<TrackSample>& track : series->samples) {
      if (!r.Size(n, kSampleBytes)) return false;
      track.resize(n);
      for (TrackSample& s : track) {
        if (!GetSample(r, s)) return false;
      }
    }
    if (!r.Size(n, sizeof(double))) return false;
    series->reference_time.resize(n);
    for (double& v : series->reference_time) {
      if (!r.Get(v)) return false;
    }
    result.series = std::move(series);
  }
  if (!r.Get(result.run_cpu_seconds) || !r.Get(result.estimator_seconds) ||
      !r.Get(track_steps)) {
    return false;
  }
  result.track_steps = track_steps;
  in = r.rest();
  return true;
}

}  // namespace avoidlab
