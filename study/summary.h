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

#include "avoidlab/record/run_record.h"
#include "avoidlab/record/success_bands.h"
#include "avoidlab/stats/distribution.h"
#include "avoidlab/stats/wilson.h"

namespace avoidlab {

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
