#include "avoidlab/comparison/compare_report.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/common/not_a_number.h"
#include "avoidlab/comparison/compare_tables.h"
#include "avoidlab/comparison/tune_variants.h"
#include "avoidlab/config/config_io.h"
#include "avoidlab/estimators/estimator_registry.h"
#include "avoidlab/metrics/series_aggregate.h"
#include "avoidlab/metrics/series_table.h"
#include "avoidlab/metrics/track_metrics_recorder.h"
#include "avoidlab/record/markdown_table.h"
#include "avoidlab/record/runs_csv.h"
#include "avoidlab/record/success_bands.h"
#include "avoidlab/stats/mcnemar.h"
#include "avoidlab/study/atomic_files.h"
#include "avoidlab/study/study.h"

namespace avoidlab {
namespace {

struct Moment {
  const char* label;
  double TrackMetrics::*error;
  double TrackMetrics::*bound;
  double TrackMetrics::*bearings_only;  // null: not recorded
};
constexpr Moment kMoments[] = {
    {"end of pre-run", &TrackMetrics::error_prerun_end,
     &TrackMetrics::crlb_prerun_end, nullptr},
    {"time-to-go 5 s", &TrackMetrics::error_tgo5, &TrackMetrics::crlb_tgo5,
     &TrackMetrics::crlb_bearings_only_tgo5},
    {"closest approach", &TrackMetrics::error_closest,
     &TrackMetrics::crlb_closest, &TrackMetrics::crlb_bearings_only_closest}};

std::string ScopeName(int obstacle) {
  return obstacle < 0 ? std::string("all")
                      : fmt::format("obstacle{}", obstacle + 1);
}

std::string Num(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.{}g}", v, digits);
}
std::string Pct(double fraction) {
  return std::isfinite(fraction) ? fmt::format("{:.1f}", 100.0 * fraction)
                                 : "-";
}

// Object j's value of a per-run track metric in run r (NaN without
// metrics); `field` maps TrackMetrics to the value.
template <class Field>
double Metric(const EpisodeResult& r, int j, Field field) {
  const auto ju = static_cast<std::size_t>(j);
  return r.has_metrics && ju < r.tracks.size() ? field(r.tracks[ju].metrics)
                                               : kNaN;
}

template <class Field>
double MeanMetric(const VariantOutcome& v, int j, Field field) {
  double sum = 0.0;
  long long n = 0;
  for (const EpisodeResult& r : v.results) {
    const double x = Metric(r, j, field);
    if (std::isfinite(x)) sum += x, ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : kNaN;
}

// The named per-run metric over the runs where it is finite: its median,
// and the fraction of them above zero.
struct MetricSpread {
  long long runs = 0;
  double median = kNaN, positive = kNaN;
};
template <class Field>
MetricSpread SpreadOfMetric(const VariantOutcome& v, int j, Field field) {
  std::vector<double> x;
  for (const EpisodeResult& r : v.results) {
    const double value = Metric(r, j, field);
    if (std::isfinite(value)) x.push_back(value);
  }
  MetricSpread s;
  s.runs = static_cast<long long>(x.size());
  if (x.empty()) return s;
  std::sort(x.begin(), x.end());
  const std::size_t mid = x.size() / 2;
  s.median = x.size() % 2 ? x[mid] : 0.5 * (x[mid - 1] + x[mid]);
  s.positive = static_cast<double>(std::count_if(
                   x.begin(), x.end(), [](double e) { return e > 0.0; })) /
               static_cast<double>(x.size());
  return s;
}

}  // namespace

namespace {

// Band `band` of `scope` of a variant (`hits`) against the runs of `other`
// (the baseline, or the reference), paired run by run.
PairedRow PairedBand(const std::string& variant, int scope, int band,
                     const std::vector<EpisodeResult>& other,
                     const std::vector<bool>& hits) {
  PairedRow row;
  row.variant = variant;
  row.scope = ScopeName(scope);
  row.band = band;
  row.counts = CountPairs(BandIndicators(other, band, scope), hits);
  row.difference = NewcombePairedDifference(row.counts);
  row.p = ExactMcNemarPValue(row.counts.only_baseline, row.counts.only_variant);
  row.p_holm = kNaN;
  return row;
}

}  // namespace

CompareTables BuildTables(const ComparePlan& plan,
                          const CompareOutcome& outcome) {
  CompareTables t;
  const int obstacles = plan.base.scenario.obstacles;
  const int base = plan.baseline_index;
  const auto& base_results =
      outcome.variants[static_cast<std::size_t>(base)].results;
  const int reference = plan.reference_index;
  static const std::vector<EpisodeResult> kNone;
  const auto& reference_results =
      reference >= 0
          ? outcome.variants[static_cast<std::size_t>(reference)].results
          : kNone;
  std::vector<int> scopes;
  for (int i = 0; i < obstacles; ++i) scopes.push_back(i);
  scopes.push_back(-1);
  std::vector<std::size_t> family;  // paired rows in the Holm family
  for (std::size_t v = 0; v < outcome.variants.size(); ++v) {
    const VariantOutcome& o = outcome.variants[v];
    for (int scope : scopes) {
      for (int band = 1; band <= kBandCount; ++band) {
        const std::vector<bool> hits = BandIndicators(o.results, band, scope);
        const long long k = std::count(hits.begin(), hits.end(), true);
        t.bands.push_back(
            {o.name, ScopeName(scope), band,
             WilsonProportion(k, static_cast<long long>(hits.size()))});
        if (reference >= 0 && static_cast<int>(v) != reference) {
          t.gap.push_back(
              PairedBand(o.name, scope, band, reference_results, hits));
        }
        if (static_cast<int>(v) == base || static_cast<int>(v) == reference) {
          continue;
        }
        PairedRow row = PairedBand(o.name, scope, band, base_results, hits);
        // Open loop: a variant with the baseline's guidance flies the
        // baseline's trajectory, so its bands equal the baseline's by
        // construction; such rows stay out of the Holm family.
        const bool same_flight =
            plan.mode == CompareMode::kOpenLoop &&
            ConfigToJson(plan.variants[v].config)["guidance"] ==
                ConfigToJson(plan.variants[static_cast<std::size_t>(base)]
                                 .config)["guidance"];
        if (scope < 0 && !same_flight) family.push_back(t.paired.size());
        t.paired.push_back(row);
      }
    }
    // Accuracy against the bound at the stated moments.
    for (int j = 0; j <= obstacles; ++j) {
      for (const Moment& m : kMoments) {
        double se = 0.0, sb = 0.0, sbo = 0.0;
        long long n = 0, n_bo = 0;
        std::vector<double> ratios;
        for (const EpisodeResult& r : o.results) {
          const double e = Metric(r, j, std::mem_fn(m.error));
          const double b = Metric(r, j, std::mem_fn(m.bound));
          if (!std::isfinite(e) || !std::isfinite(b)) continue;
          se += e * e;
          sb += b * b;
          ++n;
          ratios.push_back(e / b);
          const double bo = m.bearings_only
                                ? Metric(r, j, std::mem_fn(m.bearings_only))
                                : kNaN;
          if (std::isfinite(bo)) sbo += bo * bo, ++n_bo;
        }
        MomentRow row{o.name, ObjectLabel(j, obstacles + 1), m.label, n};
        row.rmse = row.bound = row.efficiency = kNaN;
        row.ratio_median = row.ratio_p90 = row.bearings_only_bound = kNaN;
        if (n > 0) {
          row.rmse = std::sqrt(se / static_cast<double>(n));
          row.bound = std::sqrt(sb / static_cast<double>(n));
          row.efficiency = row.rmse / row.bound;
          row.ratio_median = Quantile(ratios, 0.5);
          row.ratio_p90 = Quantile(ratios, 0.9);
          row.ratio_above10 =
              std::count_if(ratios.begin(), ratios.end(),
                            [](double x) { return !(x <= 10.0); });
        }
        row.bearings_only_runs = n_bo;
        if (n_bo > 0) row.bearings_only_bound = std::sqrt(sbo / n_bo);
        t.moments.push_back(row);
      }
    }
  }
  std::vector<double> p;
  for (std::size_t i : family) p.push_back(t.paired[i].p);
  const std::vector<double> adjusted = HolmAdjust(p);
  for (std::size_t i = 0; i < family.size(); ++i) {
    t.paired[family[i]].p_holm = adjusted[i];
  }
  t.daa = BuildDaaRows(plan, outcome);
  return t;
}

namespace {

// report.md's sections, in order; each returns its Markdown.

std::string HeaderSection(const ComparePlan& plan,
                          const CompareOutcome& outcome) {
  return fmt::format(
      "# Comparison: {}\n\n- Mode: **{}** ({}).\n- Runs per variant: {} (run "
      "indices 0..{} of seed {}, the same for every variant: common random "
      "numbers).\n- Stopping rule: {}.\n- Baseline: `{}`. Wall time {:.1f} s "
      "on {} threads.\n\n",
      plan.source, kCompareModeNames[static_cast<int>(plan.mode)],
      plan.mode == CompareMode::kOpenLoop
          ? "guidance flies on the truth, so the variants with the same "
            "guidance law fly identical trajectories and their estimators "
            "see the same bearings; a track that fails numerically freezes "
            "and counts as diverged"
          : "each variant flies on its own estimates",
      outcome.runs, outcome.runs - 1, plan.base.monte_carlo.seed,
      outcome.stopping_rule, plan.baseline, outcome.wall_seconds,
      outcome.threads);
}

// When the obstacles move: which variants' obstacle estimators assume a
// still object, and which carry a velocity (docs/estimators.md).
std::string MovingWorldNote(const ComparePlan& plan) {
  if (!plan.base.scenario.motion_model().moves()) return "";
  std::vector<std::string> still, moving;
  for (const CompareVariant& v : plan.variants) {
    if (v.config.sim.belief == BeliefSource::kTruth) continue;  // reference
    const std::string& name = v.config.estimator.obstacles;
    const EstimatorRegistration* e = FindEstimator(name);
    const bool carries_velocity =
        e && e->state == EstimatedState::kPositionVelocity;
    (carries_velocity ? moving : still)
        .push_back(fmt::format("`{}` ({})", v.name, name));
  }
  auto list = [](const std::vector<std::string>& names) {
    return names.empty() ? std::string("none")
                         : fmt::format("{}", fmt::join(names, ", "));
  };
  return fmt::format(
      "\nThe obstacles move (`scenario.object_motion = {}`). Variants whose "
      "obstacle estimator assumes a still object: {}. Variants whose "
      "estimator carries the object's velocity: {}.\n",
      kObjectMotionNames[static_cast<std::size_t>(
          plan.base.scenario.object_motion)],
      list(still), list(moving));
}

std::string VariantsSection(const ComparePlan& plan,
                            const CompareOutcome& outcome) {
  MarkdownTable table({"variant", "description", "overrides"});
  for (const CompareVariant& v : plan.variants) {
    std::string sets;
    for (const std::string& o : v.overlays) {
      sets += fmt::format("overlay `{}`; ", o);
    }
    for (const std::string& s : v.sets) sets += fmt::format("`{}`; ", s);
    table.Row({"`" + v.name + "`", v.description,
               sets.empty() ? "(base config)" : sets});
  }
  std::string md = "## Variants\n\n" + table.Text();
  md += MovingWorldNote(plan);
  if (!outcome.tuning.empty()) {
    md += fmt::format("\n{}", TunedVariantsMarkdown(plan, outcome));
  }
  return md;
}

std::string IntervalText(const Proportion& p) {
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", p.percent, p.lo, p.hi);
}

// A variant's gap to the perfect-information reference in band `band` of
// `scope`: "-4.2 [-6.1, -2.5], p 3e-05"; "-" for the reference itself.
std::string GapText(const CompareTables& t, const std::string& variant,
                    const std::string& scope, int band) {
  for (const PairedRow& r : t.gap) {
    if (r.variant != variant || r.scope != scope || r.band != band) continue;
    return fmt::format("{:+.1f} [{:+.1f}, {:+.1f}], p {:.2g}",
                       100.0 * r.difference.difference, 100.0 * r.difference.lo,
                       100.0 * r.difference.hi, r.p);
  }
  return "-";
}

// From bands.csv's rows: every obstacle at once, then (with more than one)
// S-1 and S-5 of each; with the reference, each S-1's gap to it (gap.csv).
std::string BandsSection(const ComparePlan& plan, const CompareOutcome& outcome,
                         const CompareTables& t) {
  const bool gap = plan.reference_index >= 0;
  const std::string gap_column =
      "S-1 gap to perfect information (points, 95 % CI, McNemar p)";
  std::vector<std::string> columns = {"variant", "S-1", "S-2",
                                      "S-3",     "S-4", "S-5"};
  if (gap) columns.push_back(gap_column);
  MarkdownTable all(columns);
  for (const VariantOutcome& o : outcome.variants) {
    std::vector<std::string> row = {"`" + o.name + "`"};
    for (const BandRow& r : t.bands) {
      if (r.variant == o.name && r.scope == "all") {
        row.push_back(IntervalText(r.proportion));
      }
    }
    row.resize(6);
    if (gap) row.push_back(GapText(t, o.name, "all", 1));
    all.Row(std::move(row));
  }
  std::string md =
      "\n## Success bands, all obstacles (% of runs, 95 % Wilson "
      "interval)\n\n" +
      all.Text();
  const int obstacles = plan.base.scenario.obstacles;
  if (obstacles <= 1) return md;
  std::vector<std::string> each_columns = {"variant", "obstacle", "S-1", "S-5"};
  if (gap) each_columns.push_back(gap_column);
  MarkdownTable each(each_columns);
  for (const VariantOutcome& o : outcome.variants) {
    for (int i = 0; i < obstacles; ++i) {
      std::string s1, s5;
      for (const BandRow& r : t.bands) {
        if (r.variant != o.name || r.scope != ScopeName(i)) continue;
        if (r.band == 1) s1 = IntervalText(r.proportion);
        if (r.band == 5) s5 = IntervalText(r.proportion);
      }
      std::vector<std::string> row = {"`" + o.name + "`", std::to_string(i + 1),
                                      s1, s5};
      if (gap) row.push_back(GapText(t, o.name, ScopeName(i), 1));
      each.Row(std::move(row));
    }
  }
  return md + "\nPer obstacle (S-1 and S-5):\n\n" + each.Text();
}

// From gap.csv's rows of every obstacle at once.
std::string GapSection(const ComparePlan& plan, const CompareTables& t) {
  if (plan.reference_index < 0) return "";
  MarkdownTable table({"variant", "S-1", "S-2", "S-3", "S-4", "S-5"});
  for (const CompareVariant& v : plan.variants) {
    if (v.name == kPerfectInformationVariant) continue;
    std::vector<std::string> row = {"`" + v.name + "`"};
    for (int band = 1; band <= kBandCount; ++band) {
      row.push_back(GapText(t, v.name, "all", band));
    }
    table.Row(std::move(row));
  }
  return fmt::format(
             "\n## The gap to perfect information (all obstacles)\n\n"
             "Each variant's success minus that of `{}` -- the baseline "
             "`{}` flown on the true positions and velocities, no estimator "
             "(`compare.perfect_information`) -- on the same runs, in "
             "percentage points: Newcombe's 95 % interval and the exact "
             "McNemar p (`gap.csv`).\n\n",
             kPerfectInformationVariant, plan.baseline) +
         table.Text();
}

// From paired.csv's rows of every obstacle at once.
std::string PairedSection(const ComparePlan& plan, const CompareTables& t) {
  MarkdownTable table({"variant", "band", "difference [95 % CI] (points)",
                       "only baseline / only variant", "p", "p (Holm)"});
  for (const PairedRow& r : t.paired) {
    if (r.scope != "all") continue;
    table.Row(
        {"`" + r.variant + "`", fmt::format("S-{}", r.band),
         fmt::format("{:+.1f} [{:+.1f}, {:+.1f}]",
                     100.0 * r.difference.difference, 100.0 * r.difference.lo,
                     100.0 * r.difference.hi),
         fmt::format("{} / {}", r.counts.only_baseline, r.counts.only_variant),
         fmt::format("{:.2g}", r.p), fmt::format("{:.2g}", r.p_holm)});
  }
  return fmt::format(
             "\n## Paired differences against `{}` (all obstacles)\n\n"
             "Difference of success percentages on the same runs (variant "
             "minus baseline) with Newcombe's hybrid score interval; the "
             "exact McNemar test on the discordant runs; p adjusted by Holm "
             "over the {} comparisons of every variant x S-1..S-5 (in open "
             "loop without the variants that fly the baseline's guidance, "
             "whose bands equal the baseline's by construction: their Holm p "
             "is '-').\n\n",
             plan.baseline,
             std::count_if(t.paired.begin(), t.paired.end(),
                           [](const PairedRow& r) {
                             return r.scope == "all" && std::isfinite(r.p_holm);
                           })) +
         table.Text();
}

std::string ConsistencySection(const ComparePlan& plan,
                               const CompareOutcome& outcome) {
  const int obstacles = plan.base.scenario.obstacles;
  MarkdownTable table({"variant", "object", "NEES coverage % (lowest step)",
                       "ANEES median", "in band %", "native ANEES median",
                       "in band %", "ANIS median", "in band %"});
  for (const VariantOutcome& o : outcome.variants) {
    for (int j = 0; j <= obstacles; ++j) {
      const ConsistencySummary c = o.aggregate->Consistency(j);
      table.Row({"`" + o.name + "`", ObjectLabel(j, obstacles + 1),
                 fmt::format("{} ({})", Pct(c.mean_nees_coverage),
                             Pct(c.min_nees_coverage)),
                 Num(c.median_anees), Pct(c.anees_in_band),
                 Num(c.median_anees_native), Pct(c.anees_native_in_band),
                 Num(c.median_anis), Pct(c.anis_in_band)});
    }
  }
  return "\n## Consistency after the pre-run\n\n"
         "ANEES (3 degrees of freedom, inertial frame and the estimator's "
         "native coordinates) and ANIS (2) are averaged over the runs at "
         "each time step; *in band* is the fraction of post-pre-run steps "
         "whose average lies inside the two-sided 95 % chi-square band for "
         "that step's number of runs (a consistent filter: about 95 %). "
         "*median* is the median over those steps of the per-step average "
         "(expected 3, 3 and 2; the means, which a few steps with a nearly "
         "singular P can dominate, are in summary.json). *NEES coverage* is, "
         "per step, the share of runs whose own inertial NEES lies inside "
         "the two-sided 95 % chi-square(3) interval [0.216, 9.35] of one "
         "NEES, averaged over the post-pre-run steps (and its lowest step): "
         "about 95 % for a consistent filter, and a handful of runs cannot "
         "move it by more than their share.\n\n" +
         table.Text();
}

std::string SigmaBoundSection(const CompareOutcome& outcome) {
  MarkdownTable table({"variant", "1 sigma", "2 sigma", "3 sigma"});
  for (const VariantOutcome& o : outcome.variants) {
    std::vector<std::string> row = {"`" + o.name + "`"};
    for (int k = 1; k <= 3; ++k) {
      std::string cell;
      for (int c = 0; c < 3; ++c) {
        cell += (c ? " / " : "") +
                Pct(MeanMetric(o, 0, [k, c](const TrackMetrics& m) {
                  return m.within_sigma[k - 1][c];
                }));
      }
      row.push_back(cell);
    }
    table.Row(std::move(row));
  }
  return "\n## Sigma-bound test, obstacle 1 (Figs 11-12)\n\n"
         "Mean over runs of the fraction of post-pre-run steps with "
         "|e_i| <= k sqrt(P_ii), per native component x0, x1, x2 (for the "
         "spherical EKF r, theta, phi; for the Cartesian EKF and the "
         "smoother x, y, z). Gaussian and consistent: 68.3, 95.4, 99.7 "
         "%.\n\n" +
         table.Text();
}

// From estimation.csv's rows.
std::string BoundSection(const CompareTables& t) {
  MarkdownTable table({"variant", "object", "moment", "runs", "ratio median",
                       "ratio p90", "runs > 10x", "RMSE [m]", "sqrt CRLB [m]",
                       "RMSE / sqrt CRLB",
                       "bearings-only sqrt CRLB [m] (runs)"});
  for (const MomentRow& r : t.moments) {
    table.Row({"`" + r.variant + "`", r.object, r.moment,
               std::to_string(r.runs), Num(r.ratio_median, 3),
               Num(r.ratio_p90, 3), std::to_string(r.ratio_above10),
               Num(r.rmse, 4), Num(r.bound, 4), Num(r.efficiency, 3),
               fmt::format("{} ({})", Num(r.bearings_only_bound, 4),
                           r.bearings_only_runs)});
  }
  return "\n## Accuracy against the Cramér-Rao bound\n\n"
         "Per run, the ratio of the inertial position error to the bound "
         "sqrt(trace CRLB) along that run's own trajectory: its median, 90th "
         "percentile and the number of runs above 10 (lost runs), over the "
         "runs that reached the moment without failing; beside them the "
         "classic RMSE / sqrt(mean trace CRLB), which a few lost runs "
         "dominate. An efficient estimator has RMSE / sqrt CRLB near 1 and, "
         "since a single run's ratio is a square root of a weighted "
         "chi-square, a median between 0.67 (one direction dominates the "
         "bound) and 0.89 (all three equal) and a 90th percentile between "
         "1.44 and 1.64. The bound's information: every bearing the camera "
         "delivered, at the true geometry with the world's true noise (and "
         "what the range-dependent size of that noise tells about the "
         "range), plus the run's range guess as a Gaussian range measurement "
         "with the spread the world draws it with "
         "(scenario.range_guess_error / sqrt 3 of the true range), the same "
         "for every variant; the bearings-only bound (no range guess) is "
         "beside it where the bearings alone make it finite "
         "(docs/compare.md, What the bound assumes).\n\n" +
         table.Text();
}

std::string RangeBiasSection(const ComparePlan& plan,
                             const CompareOutcome& outcome) {
  const int obstacles = plan.base.scenario.obstacles;
  MarkdownTable table({"variant", "object", "runs", "(r_hat-r)/r tgo 5 s",
                       "too far %", "(r_hat-r)/r closest", "too far %",
                       "r_hat-r tgo 5 s [m]", "start [m]", "updates [m]",
                       "outwards %", "prediction excess [m]"});
  for (const VariantOutcome& o : outcome.variants) {
    for (int j = 0; j <= obstacles; ++j) {
      auto spread = [&](double TrackMetrics::*field) {
        return SpreadOfMetric(o, j, std::mem_fn(field));
      };
      const MetricSpread tgo5 = spread(&TrackMetrics::range_error_rel_tgo5);
      const MetricSpread closest =
          spread(&TrackMetrics::range_error_rel_closest);
      const MetricSpread updates = spread(&TrackMetrics::range_by_updates_tgo5);
      table.Row(
          {"`" + o.name + "`", ObjectLabel(j, obstacles + 1),
           std::to_string(tgo5.runs), Num(tgo5.median, 3), Pct(tgo5.positive),
           Num(closest.median, 3), Pct(closest.positive),
           Num(spread(&TrackMetrics::range_error_tgo5).median, 4),
           Num(spread(&TrackMetrics::range_start_tgo5).median, 4),
           Num(updates.median, 4), Pct(updates.positive),
           Num(spread(&TrackMetrics::range_prediction_excess_tgo5).median, 3)});
    }
  }
  return "\n## Range bias\n\n"
         "Signed relative range error (r_hat - r) / r of the estimate at 5 s "
         "to go and at the closest approach: the median over the runs that "
         "reached the moment, and the share of them with the object "
         "estimated too far. At 5 s to go, the signed range error r_hat - r "
         "[m] split by where it came from (docs/estimators.md): the track's "
         "start (its error at the first sample plus the Step 5 "
         "re-initialisation), the measurement updates since, and the "
         "predictions beyond the true range change; medians over runs (a "
         "range estimate near infinity makes means meaningless), with the "
         "share of runs in which the updates moved the estimate outwards. "
         "An unbiased filter has medians near 0 and shares near 50 %.\n\n" +
         table.Text();
}

std::string CostSection(const ComparePlan& plan,
                        const CompareOutcome& outcome) {
  MarkdownTable table({"variant", "failed %", "timeouts", "diverged ob1 %",
                       "failure codes", "CPU ms per run", "us per track-step"});
  for (const VariantOutcome& o : outcome.variants) {
    std::string codes;
    for (const auto& [code, n] : o.summary.failure_codes) {
      codes += fmt::format("{} {}; ", code, n);
    }
    double run_s = 0.0, est_s = 0.0;
    long long track_steps = 0;
    for (const EpisodeResult& r : o.results) {
      run_s += r.run_cpu_seconds;
      est_s += r.estimator_seconds;
      track_steps += r.track_steps;
    }
    table.Row(
        {"`" + o.name + "`",
         fmt::format("{:.1f}", 100.0 * o.summary.failed /
                                   std::max<long long>(1, o.summary.runs)),
         std::to_string(o.summary.timeouts),
         Pct(MeanMetric(o, 0, std::mem_fn(&TrackMetrics::diverged))),
         codes.empty() ? "-" : codes,
         fmt::format("{:.1f}",
                     1e3 * run_s / std::max<std::size_t>(1, o.results.size())),
         fmt::format("{:.2f}",
                     track_steps > 0 ? 1e6 * est_s / track_steps : 0.0)});
  }
  return fmt::format(
             "\n## Divergence, failures and cost\n\n"
             "A track diverged when its run failed, it froze after a "
             "failure, or its final position error exceeds {} of its own "
             "sigma sqrt(trace P). Cost: CPU time per run on its worker "
             "thread, and wall time per track-step of the estimator calls "
             "(measurement step + time update).\n\n",
             plan.base.metrics.divergence_sigmas) +
         table.Text();
}

}  // namespace

std::string ReportMarkdown(const ComparePlan& plan,
                           const CompareOutcome& outcome,
                           const CompareTables& t) {
  return HeaderSection(plan, outcome) + VariantsSection(plan, outcome) +
         BandsSection(plan, outcome, t) + GapSection(plan, t) +
         PairedSection(plan, t) + DaaSection(plan, t.daa) +
         ConsistencySection(plan, outcome) + SigmaBoundSection(outcome) +
         BoundSection(t) + RangeBiasSection(plan, outcome) +
         CostSection(plan, outcome) +
         "\n## Files\n\n`bands.csv`, `paired.csv`, `gap.csv`, "
         "`estimation.csv`, `daa.csv`, "
         "`series_time.csv` (every 0.1 s), `series_tgo.csv` (time-to-go "
         "bins), `summary.json`, `manifest.json`, `variants/<name>/runs.csv` "
         "and `timing.csv` (timings are not deterministic, so never in "
         "runs.csv). Plots: `experiments/plots/make_all.py DIR`.\n";
}

nlohmann::json CompareSummaryJson(const ComparePlan& plan,
                                  const CompareOutcome& outcome,
                                  const CompareTables& t) {
  nlohmann::json j;
  j["mode"] = kCompareModeNames[static_cast<int>(plan.mode)];
  j["baseline"] = plan.baseline;
  j["runs_per_variant"] = outcome.runs;
  j["seed"] = plan.base.monte_carlo.seed;
  j["batches"] = outcome.batches;
  j["stopping_rule"] = outcome.stopping_rule;
  j["widest_interval_points"] = outcome.widest_interval;
  j["wall_seconds"] = outcome.wall_seconds;
  j["threads"] = outcome.threads;
  if (!outcome.tuning.empty()) j["tuning"] = TunedVariantsJson(outcome.tuning);
  auto num = [](double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  };
  for (const VariantOutcome& o : outcome.variants) {
    nlohmann::json v;
    v["study"] = SummaryToJson(o.summary);
    v["consistency"] = ConsistencyToJson(*o.aggregate);
    v["wall_seconds"] = o.wall_seconds;
    j["variants"][o.name] = v;
  }
  for (const PairedRow& r : t.paired) {
    j["paired"].push_back({{"variant", r.variant},
                           {"scope", r.scope},
                           {"band", r.band},
                           {"only_baseline", r.counts.only_baseline},
                           {"only_variant", r.counts.only_variant},
                           {"difference", r.difference.difference},
                           {"lo", r.difference.lo},
                           {"hi", r.difference.hi},
                           {"p", r.p},
                           {"p_holm", num(r.p_holm)}});
  }
  for (const PairedRow& r : t.gap) {
    j["perfect_information_gap"].push_back(
        {{"variant", r.variant},
         {"scope", r.scope},
         {"band", r.band},
         {"only_reference", r.counts.only_baseline},
         {"only_variant", r.counts.only_variant},
         {"difference", r.difference.difference},
         {"lo", r.difference.lo},
         {"hi", r.difference.hi},
         {"p", r.p}});
  }
  for (const DaaRow& r : t.daa) {
    j["daa"].push_back(
        {{"variant", r.variant},
         {"nmac_runs", r.nmac.successes},
         {"trials", r.nmac.trials},
         {"nmac_difference", num(r.nmac_difference.difference)},
         {"nmac_p", num(r.nmac_p)},
         {"separation_median", num(r.separation_median)},
         {"separation_min", num(r.separation_min)},
         {"hsep_median_m", num(r.hsep_median)},
         {"first_avoidance_median_s", num(r.first_avoidance_median)},
         {"commit_miss_error_median_m", num(r.commit_miss_error_median)},
         {"extra_path_mean_m", num(r.extra_path_mean)},
         {"extra_time_mean_s", num(r.extra_time_mean)},
         {"extra_path_difference_m", num(r.extra_path_difference)},
         {"extra_path_lo_m", num(r.extra_path_lo)},
         {"extra_path_hi_m", num(r.extra_path_hi)},
         {"extra_path_p", num(r.extra_path_p)}});
  }
  if (plan.reference_index >= 0) {
    j["perfect_information"] = std::string(kPerfectInformationVariant);
  }
  for (const MomentRow& r : t.moments) {
    j["accuracy"].push_back(
        {{"variant", r.variant},
         {"object", r.object},
         {"moment", r.moment},
         {"runs", r.runs},
         {"rmse_m", num(r.rmse)},
         {"crlb_root_mean_m", num(r.bound)},
         {"efficiency", num(r.efficiency)},
         {"ratio_median", num(r.ratio_median)},
         {"ratio_p90", num(r.ratio_p90)},
         {"ratio_above10", r.ratio_above10},
         {"crlb_bearings_only_root_mean_m", num(r.bearings_only_bound)},
         {"crlb_bearings_only_runs", r.bearings_only_runs}});
  }
  return j;
}

Status StageComparison(StudyDirectory& dir, const ComparePlan& plan,
                       const CompareOutcome& outcome, const CompareTables& t,
                       const std::string& report,
                       const nlohmann::json& summary) {
  const int obstacles = plan.base.scenario.obstacles;
  Table time_series(SeriesSchema(false));
  Table tgo_series(SeriesSchema(true));
  for (std::size_t i = 0; i < outcome.variants.size(); ++i) {
    const VariantOutcome& o = outcome.variants[i];
    const std::string variant = "variants/" + o.name + "/";
    if (Status s =
            dir.StageRuns(variant + "runs.csv", o.results,
                          {obstacles, /*with_metrics=*/true,
                           plan.variants[i].config.association.enabled()});
        !s.ok()) {
      return s;
    }
    if (Status s = dir.Stage(variant + "timing.csv", TimingCsv(o.results));
        !s.ok()) {
      return s;
    }
    const int stride = SeriesTimeStride(plan.variants[i].config.sim.dt);
    AppendSeriesRows(time_series, o.name, *o.aggregate, false, stride);
    AppendSeriesRows(tgo_series, o.name, *o.aggregate, true, stride);
  }
  for (const Table& table :
       {BandsTable(t), PairedTable(t), GapTable(t), EstimationTable(t),
        DaaTable(t.daa), time_series, tgo_series}) {
    if (Status s = dir.Stage(table.schema().file, TableCsv(table)); !s.ok()) {
      return s;
    }
  }
  for (const auto& [name, content] :
       {std::pair<std::string, std::string>{"summary.json",
                                            summary.dump(2) + "\n"},
        {"report.md", report}}) {
    if (Status s = dir.Stage(name, content); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace avoidlab
