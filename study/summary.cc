#include "avoidlab/study/summary.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>

#include "avoidlab/record/column_values.h"

namespace avoidlab {

namespace {

// "obstacle 1 at t=12.34s: spherical_ekf: range estimate -3.2 m ..." ->
// "spherical_ekf: range estimate # m ...": the part after the time with
// numbers masked, so reasons of the same kind are counted together.
std::string ReasonClass(const std::string& reason) {
  const auto colon = reason.find("s: ");
  const std::string text =
      colon == std::string::npos ? reason : reason.substr(colon + 3);
  std::string out;
  bool in_number = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const bool starts_number =
        std::isdigit(static_cast<unsigned char>(c)) ||
        (c == '-' && i + 1 < text.size() &&
         std::isdigit(static_cast<unsigned char>(text[i + 1])) &&
         (i == 0 || text[i - 1] == ' '));
    const bool continues_number =
        in_number && (std::isdigit(static_cast<unsigned char>(c)) || c == '.' ||
                      c == 'e' || c == '+' || c == '-');
    if (continues_number) continue;
    in_number = starts_number;
    out += starts_number ? '#' : c;
  }
  return out;
}

// Bin of D/d in the 10 % histogram (the last bin holds >= 2 d), or -1 for
// NaN. Compared in double before the cast, so no ratio overflows an int.
int ClosestApproachBin(double q) {
  if (std::isnan(q)) return -1;
  const double bin = std::floor(std::max(q, 0.0) * 10.0);
  return bin >= kHistogramBins - 1 ? kHistogramBins - 1 : static_cast<int>(bin);
}

nlohmann::json ToJson(const Proportion& p) {
  return {{"successes", p.successes},
          {"runs", p.trials},
          {"percent", p.percent},
          {"wilson95_lo", p.lo},
          {"wilson95_hi", p.hi}};
}

nlohmann::json ToJson(const Distribution& d) {
  auto num = [](double v) -> nlohmann::json {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  return {{"min", num(d.min)},       {"p05", num(d.p05)},  {"p25", num(d.p25)},
          {"median", num(d.median)}, {"p75", num(d.p75)},  {"p95", num(d.p95)},
          {"max", num(d.max)},       {"mean", num(d.mean)}};
}

}  // namespace

const Distribution* StudySummary::Column(std::string_view name) const {
  for (const auto& [column, d] : columns) {
    if (column == name) return &d;
  }
  return nullptr;
}

StudySummary Summarize(const std::vector<EpisodeResult>& results) {
  StudySummary s;
  s.runs = static_cast<long long>(results.size());
  const int obstacles =
      results.empty() ? 0 : static_cast<int>(results[0].obstacles.size());
  s.bands.resize(obstacles);
  s.closest_approach_histogram.assign(obstacles,
                                      std::vector<long long>(kHistogramBins));
  std::vector<std::array<long long, kBandCount>> band_hits(obstacles);
  std::array<long long, kBandCount> all_hits{};
  for (const EpisodeResult& r : results) {
    switch (r.status) {
      case RunStatus::kOk:
        ++s.ok;
        break;
      case RunStatus::kFailed:
        ++s.failed;
        ++s.failure_reasons[ReasonClass(r.reason)];
        ++s.failure_codes[std::string(
            kFailureCodeNames[static_cast<std::size_t>(r.failure_code)])];
        break;
      case RunStatus::kTimeout:
        ++s.timeouts;
        break;
    }
    if (r.track_failures > 0) {
      ++s.runs_with_track_failures;
      ++s.track_failure_reasons[ReasonClass(r.track_failure_reason)];
    }
    for (int b = 0; b < kBandCount; ++b) {
      for (int i = 0; i < obstacles; ++i)
        band_hits[i][b] += BandSuccess(r, b + 1, i);
      all_hits[b] += BandSuccess(r, b + 1, -1);
    }
    if (r.status == RunStatus::kFailed) continue;
    for (int i = 0; i < obstacles; ++i) {
      const ObstacleOutcome& o = r.obstacles[i];
      const int bin = ClosestApproachBin(o.closest_approach / o.safety_radius);
      if (bin >= 0) ++s.closest_approach_histogram[i][bin];
    }
  }
  for (int i = 0; i < obstacles; ++i) {
    for (int b = 0; b < kBandCount; ++b) {
      s.bands[i][b] = WilsonProportion(band_hits[i][b], s.runs);
    }
  }
  for (int b = 0; b < kBandCount; ++b) {
    s.all[b] = WilsonProportion(all_hits[b], s.runs);
  }
  for (ColumnValues& c : SummarizedColumnValues(results)) {
    s.columns.emplace_back(std::move(c.name), Describe(std::move(c.values)));
  }
  return s;
}

nlohmann::json SummaryToJson(const StudySummary& s) {
  nlohmann::json j;
  j["runs"] = s.runs;
  j["ok"] = s.ok;
  j["failed"] = s.failed;
  j["timeouts"] = s.timeouts;
  j["failure_reasons"] = s.failure_reasons;
  j["runs_with_frozen_tracks"] = s.runs_with_track_failures;
  j["frozen_track_reasons"] = s.track_failure_reasons;
  j["note"] =
      "Band percentages count every run; failed runs count as not "
      "successful.";
  nlohmann::json obstacles = nlohmann::json::array();
  for (std::size_t i = 0; i < s.bands.size(); ++i) {
    nlohmann::json o;
    for (int b = 0; b < kBandCount; ++b) {
      o["bands"]["S-" + std::to_string(b + 1)] = ToJson(s.bands[i][b]);
    }
    o["closest_approach_histogram"] = {
        {"bin_width_fraction_of_d", 0.1},
        {"counts", s.closest_approach_histogram[i]},
        {"last_bin", ">= 2.0 d"}};
    obstacles.push_back(o);
  }
  j["obstacles"] = obstacles;
  for (int b = 0; b < kBandCount; ++b) {
    j["all_obstacles"]["S-" + std::to_string(b + 1)] = ToJson(s.all[b]);
  }
  j["failure_codes"] = s.failure_codes;
  nlohmann::json columns = nlohmann::json::object();
  for (const auto& [name, d] : s.columns) columns[name] = ToJson(d);
  j["columns"] = columns;
  j["columns_note"] =
      "Per runs.csv column: min, quantiles, max and mean of its finite "
      "values, over the runs that did not fail (the track metrics: over "
      "every run; docs/outputs.md says which).";
  return j;
}

}  // namespace avoidlab
