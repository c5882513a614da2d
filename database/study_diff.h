#pragma once

// Two studies of the database side by side (`avoidlab studies diff A B`):
// the settings that differ, each study's success bands from its runs
// tables, and, where the two studies flew the same encounters (the same
// seed and scenario: common random numbers), the paired tests of their
// bands on the runs they share.

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "avoidlab/database/study_database.h"
#include "avoidlab/record/success_bands.h"
#include "avoidlab/stats/mcnemar.h"
#include "avoidlab/stats/paired_statistics.h"
#include "avoidlab/stats/wilson.h"

namespace avoidlab {

// One leaf ("monte_carlo.runs") whose values differ; "(none)" where a
// study has no such key.
struct SettingDifference {
  std::string key, a, b;
};
std::vector<SettingDifference> DifferingSettings(const nlohmann::json& a,
                                                 const nlohmann::json& b);

// The bands of one runs table of a study: S-1 .. S-5 of every obstacle at
// once (S{b}_all), failed runs counting as outside every band.
struct PartBands {
  std::string part;  // "" for the study's own runs; "variants/ekf", ...
  long long runs = 0;
  long long failed = 0;
  std::array<Proportion, kBandCount> bands{};
  // run index -> inside S-b, for the paired tests.
  std::map<long long, std::array<bool, kBandCount>> inside;
};
Status ReadStudyBands(StudyDatabase& database, long long id,
                      std::vector<PartBands>& parts);
// The bands of one runs table (false when it is not one: no run, status or
// S{b}_all columns).
bool BandsOfRuns(const Table& runs, const std::string& part, PartBands& bands);

// Why two studies' runs are not common ("the seeds differ (1, 2)"), or ""
// when run i of one is run i of the other.
std::string CommonRunsReason(const StudyRow& a, const StudyRow& b);

// The parts of two studies that correspond, as indices into each: those
// of the same name in both, or the only part of each.
std::vector<std::pair<std::size_t, std::size_t>> MatchParts(
    const std::vector<PartBands>& a, const std::vector<PartBands>& b);

// The paired tests of part `a` against part `b` on their common runs:
// B - A with Newcombe's interval and the exact McNemar p-value.
struct PairedBands {
  long long common = 0;
  std::array<PairedCounts, kBandCount> counts{};
  std::array<PairedDifference, kBandCount> difference{};
  std::array<double, kBandCount> p_value{};
};
PairedBands PairBands(const PartBands& a, const PartBands& b);

}  // namespace avoidlab
