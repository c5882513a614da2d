#include "avoidlab/comparison/compare_tables.h"

namespace avoidlab {

const TableSchema& BandsSchema() {
  using enum CellType;
  static const TableSchema schema{
      "bands",
      "bands.csv",
      "every variant's success bands with their 95 % Wilson intervals",
      {{"variant", kText, "", "the variant's name"},
       {"scope", kText, "",
        "obstacle1..obstacleN (that obstacle), or all (every obstacle at "
        "once)"},
       {"band", kInteger, "", "the success band S-1..S-5 (1..5)"},
       {"successes", kInteger, "", "runs inside the band"},
       {"trials", kInteger, "", "runs"},
       {"percent", kReal, "%", "successes / trials", false},
       {"lo", kReal, "%", "lower end of the 95 % Wilson interval", false},
       {"hi", kReal, "%", "upper end of the 95 % Wilson interval", false}}};
  return schema;
}

namespace {

// The columns paired.csv and gap.csv share: a variant against `other`
// ("baseline" or "reference"), band by band on the same runs.
std::vector<TableColumn> PairedBandColumns(const std::string& other) {
  using enum CellType;
  return {{"variant", kText, "", "the variant's name"},
          {"scope", kText, "", "obstacle1..obstacleN, or all"},
          {"band", kInteger, "", "the success band (1..5)"},
          {"both", kInteger, "", "runs inside the band for both"},
          {"only_" + other, kInteger, "",
           "runs inside the band for the " + other + " only"},
          {"only_variant", kInteger, "",
           "runs inside the band for the variant only"},
          {"neither", kInteger, "", "runs inside the band for neither"},
          {"difference_percent", kReal, "points",
           "variant minus " + other + " success, in percentage points", false},
          {"lo", kReal, "points",
           "lower end of Newcombe's 95 % interval of the difference", false},
          {"hi", kReal, "points",
           "upper end of Newcombe's 95 % interval of the difference", false},
          {"p", kReal, "", "exact McNemar p on the discordant runs", false}};
}

// The cells of those columns.
void PairedBandCells(Table& table, const PairedRow& r) {
  table.Text(r.variant);
  table.Text(r.scope);
  table.Integer(r.band);
  table.Integer(r.counts.both);
  table.Integer(r.counts.only_baseline);
  table.Integer(r.counts.only_variant);
  table.Integer(r.counts.neither);
  table.Real(100.0 * r.difference.difference);
  table.Real(100.0 * r.difference.lo);
  table.Real(100.0 * r.difference.hi);
  table.Real(r.p);
}

}  // namespace

const TableSchema& PairedSchema() {
  static const TableSchema schema = [] {
    TableSchema s{"paired", "paired.csv",
                  "every variant against the baseline on the same runs",
                  PairedBandColumns("baseline")};
    s.columns.push_back({"p_holm", CellType::kReal, "",
                         "p adjusted by Holm over every variant x S-1..S-5 "
                         "for all obstacles",
                         true, "outside that family"});
    return s;
  }();
  return schema;
}

const TableSchema& GapSchema() {
  static const TableSchema schema{
      "gap", "gap.csv",
      "every variant against the perfect-information reference on the same "
      "runs (compare.perfect_information; no rows without it)",
      PairedBandColumns("reference")};
  return schema;
}

const TableSchema& EstimationSchema() {
  using enum CellType;
  static const TableSchema schema{
      "estimation",
      "estimation.csv",
      "accuracy against the Cramér-Rao bound at three moments of the flight",
      {{"variant", kText, "", "the variant's name"},
       {"object", kText, "", "obstacle1..obstacleN, destination"},
       {"moment", kText, "",
        "end of pre-run, time-to-go 5 s, or closest approach"},
       {"runs", kInteger, "", "runs that reached the moment with an estimate"},
       {"rmse_m", kReal, "m", "RMSE of the inertial position error", true,
        "no run reached it"},
       {"crlb_root_mean_m", kReal, "m",
        "root of the mean trace of the Cramér-Rao bound", true,
        "no run reached it"},
       {"efficiency", kReal, "", "rmse_m / crlb_root_mean_m", true,
        "no run reached it"},
       {"ratio_median", kReal, "",
        "median over the runs of error / sqrt(trace CRLB)", true,
        "no run reached it"},
       {"ratio_p90", kReal, "", "90th percentile of that ratio", true,
        "no run reached it"},
       {"ratio_above10", kInteger, "", "runs whose ratio exceeds 10"},
       {"crlb_bo_root_mean_m", kReal, "m",
        "root mean of the bearings-only bound over the runs that have one",
        true, "no run has one"},
       {"crlb_bo_runs", kInteger, "", "runs with a bearings-only bound"}}};
  return schema;
}

Table BandsTable(const CompareTables& t) {
  Table table(BandsSchema());
  for (const BandRow& r : t.bands) {
    table.Text(r.variant);
    table.Text(r.scope);
    table.Integer(r.band);
    table.Integer(r.proportion.successes);
    table.Integer(r.proportion.trials);
    table.Real(r.proportion.percent);
    table.Real(r.proportion.lo);
    table.Real(r.proportion.hi);
  }
  return table;
}

Table PairedTable(const CompareTables& t) {
  Table table(PairedSchema());
  for (const PairedRow& r : t.paired) {
    PairedBandCells(table, r);
    table.Real(r.p_holm);
  }
  return table;
}

Table GapTable(const CompareTables& t) {
  Table table(GapSchema());
  for (const PairedRow& r : t.gap) PairedBandCells(table, r);
  return table;
}

Table EstimationTable(const CompareTables& t) {
  Table table(EstimationSchema());
  for (const MomentRow& r : t.moments) {
    table.Text(r.variant);
    table.Text(r.object);
    table.Text(r.moment);
    table.Integer(r.runs);
    table.Real(r.rmse);
    table.Real(r.bound);
    table.Real(r.efficiency);
    table.Real(r.ratio_median);
    table.Real(r.ratio_p90);
    table.Integer(r.ratio_above10);
    table.Real(r.bearings_only_bound);
    table.Integer(r.bearings_only_runs);
  }
  return table;
}

}  // namespace avoidlab
