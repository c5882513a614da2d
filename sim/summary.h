#pragma once

// Aggregates of a Monte Carlo study: success-band percentages with 95 %
// Wilson intervals, the closest-approach and miss-distance distributions,
// and the failures counted with their reasons.

#include <array>
#include <map>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "record/success_bands.h"
#include "sim/episode.h"

namespace avoidlab {

struct Proportion {
  long long successes = 0;
  long long trials = 0;
  double percent = 0.0;
  double lo = 0.0;  // 95 % Wilson interval, percent
  double hi = 0.0;
};
// Wilson score interval for k successes in n trials (z = 1.96).
Proportion WilsonProportion(long long successes, long long trials);

struct Distribution {
  double min = 0, p05 = 0, p25 = 0, median = 0, p75 = 0, p95 = 0, max = 0;
  double mean = 0;
};
Distribution Describe(std::vector<double> values);

struct StudySummary {
  long long runs = 0;
  long long ok = 0;
  long long failed = 0;
  long long timeouts = 0;
  std::map<std::string, long long> failure_reasons;  // reason class -> count
  std::map<std::string, long long> failure_codes;    // FailureCode name
  // sim.on_track_failure = freeze_track: runs in which a track froze.
  long long runs_with_track_failures = 0;
  std::map<std::string, long long> track_failure_reasons;
  // bands[i][k]: obstacle i, band S-(k+1); `all` = every obstacle at once.
  std::vector<std::array<Proportion, kBandCount>> bands;
  std::array<Proportion, kBandCount> all;
  std::vector<std::vector<long long>> closest_approach_histogram;  // 10 % bins
  // Every column the run record gives a statistic (RealColumn::statistic),
  // described over the runs that statistic covers, by runs.csv column name,
  // in runs.csv order.
  std::vector<std::pair<std::string, Distribution>> columns;

  // The distribution of column `name` ("D1_over_d"); null if not described.
  const Distribution* Column(std::string_view name) const;
};

// Histogram bins of D/d: [0, 0.1), [0.1, 0.2), ..., [1.9, 2.0), >= 2.0.
inline constexpr int kHistogramBins = 21;

StudySummary Summarize(const std::vector<EpisodeResult>& results);
nlohmann::json SummaryToJson(const StudySummary& summary);

}  // namespace avoidlab
