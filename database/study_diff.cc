#include "avoidlab/database/study_diff.h"

#include <fmt/format.h>

#include <set>

namespace avoidlab {
namespace {

void Flatten(const nlohmann::json& j, const std::string& prefix,
             std::map<std::string, std::string>& leaves) {
  if (j.is_object() && !j.empty()) {
    for (const auto& [key, value] : j.items()) {
      Flatten(value, prefix.empty() ? key : prefix + "." + key, leaves);
    }
    return;
  }
  leaves[prefix] = j.is_string() ? j.get<std::string>() : j.dump();
}

// The part's column `name` of row `r`, or -1 when the table has none.
int ColumnIndex(const TableSchema& schema, const std::string& name) {
  for (std::size_t k = 0; k < schema.columns.size(); ++k) {
    if (schema.columns[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

std::string ScenarioText(const StudyRow& row) {
  return row.manifest.value("config", nlohmann::json::object())
      .value("scenario", nlohmann::json())
      .dump();
}

}  // namespace

std::vector<SettingDifference> DifferingSettings(const nlohmann::json& a,
                                                 const nlohmann::json& b) {
  std::map<std::string, std::string> left, right;
  Flatten(a, "", left);
  Flatten(b, "", right);
  std::set<std::string> keys;
  for (const auto& [key, value] : left) keys.insert(key);
  for (const auto& [key, value] : right) keys.insert(key);
  std::vector<SettingDifference> out;
  for (const std::string& key : keys) {
    const auto l = left.find(key);
    const auto r = right.find(key);
    const std::string lv = l == left.end() ? "(none)" : l->second;
    const std::string rv = r == right.end() ? "(none)" : r->second;
    if (lv != rv) out.push_back({key, lv, rv});
  }
  return out;
}

Status ReadStudyBands(StudyDatabase& database, long long id,
                      std::vector<PartBands>& parts) {
  parts.clear();
  std::vector<StoredTable> tables;
  if (Status s = database.Tables(id, tables); !s.ok()) return s;
  for (const StoredTable& stored : tables) {
    if (stored.name != "runs") continue;
    std::optional<Table> table;
    if (Status s = database.ReadTable(id, stored.name, stored.part, table);
        !s.ok()) {
      return s;
    }
    if (!table) continue;
    PartBands part;
    if (!BandsOfRuns(*table, stored.part, part)) continue;
    parts.push_back(std::move(part));
  }
  return Status::Ok();
}

bool BandsOfRuns(const Table& table, const std::string& name, PartBands& part) {
  const TableSchema& schema = table.schema();
  const int run = ColumnIndex(schema, "run");
  const int status = ColumnIndex(schema, "status");
  std::array<int, kBandCount> band{};
  for (int b = 0; b < kBandCount; ++b) {
    band[b] = ColumnIndex(schema, fmt::format("S{}_all", b + 1));
  }
  if (run < 0 || status < 0 || band[0] < 0) return false;
  part = PartBands{};
  part.part = name;
  std::array<long long, kBandCount> hits{};
  for (std::size_t r = 0; r < table.rows(); ++r) {
    ++part.runs;
    part.failed += table.TextOf(r, status) == "failed";
    std::array<bool, kBandCount> inside{};
    for (int b = 0; b < kBandCount; ++b) {
      inside[b] = !table.IsEmpty(r, band[b]) && table.Number(r, band[b]) == 1.0;
      hits[b] += inside[b];
    }
    part.inside[std::llround(table.Number(r, run))] = inside;
  }
  for (int b = 0; b < kBandCount; ++b) {
    part.bands[b] = WilsonProportion(hits[b], part.runs);
  }
  return true;
}

std::string CommonRunsReason(const StudyRow& a, const StudyRow& b) {
  if (a.seed != b.seed) {
    return fmt::format("the seeds differ ({}, {})", a.seed, b.seed);
  }
  if (ScenarioText(a) != ScenarioText(b)) {
    return "the scenarios differ: run i is not the same encounter";
  }
  return "";
}

std::vector<std::pair<std::size_t, std::size_t>> MatchParts(
    const std::vector<PartBands>& a, const std::vector<PartBands>& b) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (a.size() == 1 && b.size() == 1) return {{0, 0}};
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (a[i].part == b[j].part) pairs.emplace_back(i, j);
    }
  }
  return pairs;
}

PairedBands PairBands(const PartBands& a, const PartBands& b) {
  PairedBands paired;
  std::array<std::vector<bool>, kBandCount> before, after;
  for (const auto& [run, inside] : a.inside) {
    const auto other = b.inside.find(run);
    if (other == b.inside.end()) continue;
    ++paired.common;
    for (int k = 0; k < kBandCount; ++k) {
      before[k].push_back(inside[k]);
      after[k].push_back(other->second[k]);
    }
  }
  if (paired.common == 0) return paired;
  for (int k = 0; k < kBandCount; ++k) {
    paired.counts[k] = CountPairs(before[k], after[k]);
    paired.difference[k] = NewcombePairedDifference(paired.counts[k]);
    paired.p_value[k] = ExactMcNemar(before[k], after[k]).p_value;
  }
  return paired;
}

}  // namespace avoidlab
