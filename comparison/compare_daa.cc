#include "avoidlab/comparison/compare_daa.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "avoidlab/metrics/series_aggregate.h"
#include "avoidlab/record/markdown_table.h"
#include "avoidlab/stats/mcnemar.h"
#include "avoidlab/stats/paired_t.h"

namespace avoidlab {
namespace {

double MedianOf(std::vector<double> values) {
  return values.empty() ? kNaN : Quantile(std::move(values), 0.5);
}

double MeanOf(const std::vector<double>& values) {
  if (values.empty()) return kNaN;
  double sum = 0.0;
  for (double v : values) sum += v;
  return sum / static_cast<double>(values.size());
}

// The closest any obstacle came, relative to its safety radius.
double ClosestRelative(const EpisodeResult& r) {
  double closest = kNaN;
  for (const ObstacleOutcome& o : r.obstacles) {
    closest = std::fmin(closest, o.closest_approach / o.safety_radius);
  }
  return closest;
}

double ClosestHorizontal(const EpisodeResult& r) {
  double closest = kNaN;
  for (const ObstacleOutcome& o : r.obstacles) {
    closest = std::fmin(closest, o.min_horizontal_separation);
  }
  return closest;
}

// A flight: a run that did not fail (a failed run's flight was cut short,
// so it would look safe and cheap).
bool Flew(const EpisodeResult& r) { return r.status != RunStatus::kFailed; }

DaaRow MeasuresOf(const VariantOutcome& o) {
  DaaRow row;
  row.variant = o.name;
  long long nmac = 0, trials = 0;
  std::vector<double> separation, hsep, first, commit, path, time;
  for (const EpisodeResult& r : o.results) {
    if (!Flew(r)) continue;
    const double any = AnyNmac(r);
    if (!std::isnan(any)) ++trials, nmac += any == 1.0;
    auto keep = [](std::vector<double>& into, double v) {
      if (std::isfinite(v)) into.push_back(v);
    };
    keep(separation, ClosestRelative(r));
    keep(hsep, ClosestHorizontal(r));
    keep(first, FirstAvoidanceTime(r));
    for (const ObstacleOutcome& ob : r.obstacles) {
      keep(commit, std::abs(ob.commit_cpa_miss_error));
    }
    keep(path, r.extra_path);
    keep(time, r.extra_time);
  }
  row.nmac = WilsonProportion(nmac, trials);
  row.separation_median = MedianOf(separation);
  if (!separation.empty()) {
    row.separation_min =
        *std::min_element(separation.begin(), separation.end());
  }
  row.hsep_median = MedianOf(hsep);
  row.first_avoidance_median = MedianOf(first);
  row.commit_miss_error_median = MedianOf(commit);
  row.extra_path_mean = MeanOf(path);
  row.extra_time_mean = MeanOf(time);
  return row;
}

// The variant's NMACs and extra path against the baseline's, run by run,
// on the runs both flew with the value measured.
void PairWithBaseline(const VariantOutcome& variant,
                      const VariantOutcome& baseline, DaaRow& row) {
  std::vector<bool> nmac_base, nmac_variant;
  std::vector<double> a, b;
  for (std::size_t i = 0; i < variant.results.size(); ++i) {
    const EpisodeResult& v = variant.results[i];
    const EpisodeResult& w = baseline.results[i];
    if (!Flew(v) || !Flew(w)) continue;
    if (!std::isnan(AnyNmac(v)) && !std::isnan(AnyNmac(w))) {
      nmac_variant.push_back(AnyNmac(v) == 1.0);
      nmac_base.push_back(AnyNmac(w) == 1.0);
    }
    if (std::isfinite(v.extra_path) && std::isfinite(w.extra_path)) {
      a.push_back(v.extra_path);
      b.push_back(w.extra_path);
    }
  }
  if (!nmac_base.empty()) {
    const PairedCounts counts = CountPairs(nmac_base, nmac_variant);
    row.nmac_difference = NewcombePairedDifference(counts);
    row.nmac_p = ExactMcNemarPValue(counts.only_baseline, counts.only_variant);
  }
  if (a.size() < 2) return;
  const PairedTTest t = PairedT(a, b);
  row.extra_path_difference = t.mean_difference;
  row.extra_path_lo = t.mean_difference - t.half_width_95;
  row.extra_path_hi = t.mean_difference + t.half_width_95;
  row.extra_path_p = t.p_two_sided;
}

}  // namespace

std::vector<DaaRow> BuildDaaRows(const ComparePlan& plan,
                                 const CompareOutcome& outcome) {
  std::vector<DaaRow> rows;
  const VariantOutcome& baseline =
      outcome.variants[static_cast<std::size_t>(plan.baseline_index)];
  for (std::size_t v = 0; v < outcome.variants.size(); ++v) {
    DaaRow row = MeasuresOf(outcome.variants[v]);
    if (static_cast<int>(v) != plan.baseline_index) {
      PairWithBaseline(outcome.variants[v], baseline, row);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

const TableSchema& DaaSchema() {
  using enum CellType;
  const std::string baseline_only = "the baseline's own row";
  static const TableSchema schema{
      "daa",
      "daa.csv",
      "every variant's detect-and-avoid measures over its flights (the runs "
      "that did not fail), NMACs and extra path paired against the "
      "baseline on the runs both flew",
      {{"variant", kText, "", "the variant's name"},
       {"nmac_runs", kInteger, "",
        "runs that entered an NMAC volume (nmac_any)"},
       {"trials", kInteger, "", "flights that measured it"},
       {"nmac_percent", kReal, "%", "nmac_runs / trials", false},
       {"nmac_lo", kReal, "%", "lower end of the 95 % Wilson interval", false},
       {"nmac_hi", kReal, "%", "upper end", false},
       {"nmac_difference_points", kReal, "points",
        "NMAC percentage minus the baseline's on the same runs", true,
        baseline_only},
       {"nmac_difference_lo", kReal, "points",
        "lower end of Newcombe's 95 % interval of that difference", true,
        baseline_only},
       {"nmac_difference_hi", kReal, "points", "upper end", true,
        baseline_only},
       {"nmac_p", kReal, "", "exact McNemar p on the discordant runs", true,
        baseline_only},
       {"separation_median", kReal, "",
        "median over the runs of the closest approach to any obstacle over "
        "its safety radius, min_i D_i / d_i",
        true, "no run measured it"},
       {"separation_min", kReal, "", "the smallest of those", true,
        "no run measured it"},
       {"hsep_median_m", kReal, "m",
        "median over the runs of the smallest horizontal separation from "
        "any obstacle",
        true, "no run measured it"},
       {"first_avoidance_median_s", kReal, "s",
        "median of first_avoidance_s over the runs that avoided", true,
        "no run avoided"},
       {"commit_miss_error_median_m", kReal, "m",
        "median of |commit_cpa_miss_err{i}_m| over every avoided obstacle",
        true, "no run avoided"},
       {"extra_path_mean_m", kReal, "m", "mean of extra_path_m", true,
        "no run measured it"},
       {"extra_time_mean_s", kReal, "s", "mean of extra_time_s", true,
        "no run measured it"},
       {"extra_path_difference_m", kReal, "m",
        "mean extra path minus the baseline's, paired on the runs both "
        "measured",
        true, baseline_only},
       {"extra_path_lo_m", kReal, "m",
        "lower end of the 95 % paired-t interval of that difference", true,
        baseline_only},
       {"extra_path_hi_m", kReal, "m", "upper end", true, baseline_only},
       {"extra_path_p", kReal, "", "two-sided paired-t p", true,
        baseline_only}}};
  return schema;
}

Table DaaTable(const std::vector<DaaRow>& rows) {
  Table table(DaaSchema());
  for (const DaaRow& r : rows) {
    table.Text(r.variant);
    table.Integer(r.nmac.successes);
    table.Integer(r.nmac.trials);
    table.Real(r.nmac.percent);
    table.Real(r.nmac.lo);
    table.Real(r.nmac.hi);
    table.Real(100.0 * r.nmac_difference.difference);
    table.Real(100.0 * r.nmac_difference.lo);
    table.Real(100.0 * r.nmac_difference.hi);
    table.Real(r.nmac_p);
    table.Real(r.separation_median);
    table.Real(r.separation_min);
    table.Real(r.hsep_median);
    table.Real(r.first_avoidance_median);
    table.Real(r.commit_miss_error_median);
    table.Real(r.extra_path_mean);
    table.Real(r.extra_time_mean);
    table.Real(r.extra_path_difference);
    table.Real(r.extra_path_lo);
    table.Real(r.extra_path_hi);
    table.Real(r.extra_path_p);
  }
  return table;
}

std::string DaaSection(const ComparePlan& plan,
                       const std::vector<DaaRow>& rows) {
  MarkdownTable table({"variant", "NMAC % [95 % CI]", "vs baseline (points)",
                       "min D/d: median (min)", "first avoidance (s)",
                       "CPA miss error at commit (m)", "extra path (m)",
                       "vs baseline (m)"});
  auto number = [](double v, const char* format) {
    return std::isfinite(v) ? fmt::format(fmt::runtime(format), v)
                            : std::string("-");
  };
  for (const DaaRow& r : rows) {
    const bool paired = std::isfinite(r.nmac_difference.difference);
    table.Row({"`" + r.variant + "`",
               fmt::format("{:.1f} [{:.1f}, {:.1f}]", r.nmac.percent, r.nmac.lo,
                           r.nmac.hi),
               paired ? fmt::format("{:+.1f} [{:+.1f}, {:+.1f}], p {:.2g}",
                                    100.0 * r.nmac_difference.difference,
                                    100.0 * r.nmac_difference.lo,
                                    100.0 * r.nmac_difference.hi, r.nmac_p)
                      : std::string("-"),
               number(r.separation_median, "{:.3f}") + " (" +
                   number(r.separation_min, "{:.3f}") + ")",
               number(r.first_avoidance_median, "{:.1f}"),
               number(r.commit_miss_error_median, "{:.2f}"),
               number(r.extra_path_mean, "{:.2f}"),
               std::isfinite(r.extra_path_difference)
                   ? fmt::format("{:+.2f} [{:+.2f}, {:+.2f}], p {:.2g}",
                                 r.extra_path_difference, r.extra_path_lo,
                                 r.extra_path_hi, r.extra_path_p)
                   : std::string("-")});
  }
  const ScenarioOptions& s = plan.base.scenario;
  const std::string volume =
      s.nmac == NmacVolume::kCylinder
          ? fmt::format(
                "within {} m horizontally and {} m vertically of an "
                "obstacle at once",
                s.nmac_horizontal, s.nmac_vertical)
          : std::string("inside an obstacle's safety sphere d");
  return fmt::format(
             "\n## Detect-and-avoid measures\n\n"
             "An NMAC is a run that came {} (`scenario.nmac`); min D/d is "
             "the closest approach to any obstacle over its safety radius; "
             "the first avoidance is the first step guidance steered around "
             "an obstacle, and the CPA miss error at commit the error of the "
             "closest point of approach it predicted then from its belief "
             "(median of the absolute values); the extra path is the path "
             "flown to the closest approach to the destination minus the "
             "straight line. Over each variant's flights (the runs that did "
             "not fail: a failed run's flight is cut short). Paired against "
             "`{}` on the runs both flew: NMACs by "
             "Newcombe's interval and the exact McNemar test, the extra "
             "path by the paired t-test (`daa.csv`).\n\n",
             volume, plan.baseline) +
         table.Text();
}

}  // namespace avoidlab
