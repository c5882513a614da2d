#include "avoidlab/metrics/series_table.h"

#include "avoidlab/stats/chi_square_band.h"

namespace avoidlab {
namespace {

TableSchema MakeSeriesSchema(bool by_tgo) {
  using enum CellType;
  const std::string none = "no run has it in the cell";
  return {
      by_tgo ? "series_tgo" : "series_time",
      by_tgo ? "series_tgo.csv" : "series_time.csv",
      by_tgo ? "per-step aggregates over the runs by time-to-go bin"
             : "per-step aggregates over the runs every 0.1 s of flight",
      {{"variant", kText, "", "the variant (mc: the study's label)"},
       {"object", kText, "", "obstacle1..obstacleN, destination"},
       by_tgo
           ? TableColumn{"tgo", kReal, "s",
                         "the time-to-go bin's centre (metrics.tgo_bin)", false}
           : TableColumn{"t", kReal, "s", "time since the start of the run",
                         false},
       {"runs", kInteger, "", "runs with a sample in the cell"},
       {"rmse_m", kReal, "m", "RMSE of the inertial position error"},
       {"crlb_root_trace_m", kReal, "m",
        "root of the mean trace of the Cramér-Rao bound"},
       {"crlb_range_sigma_m", kReal, "m",
        "root mean bound on the line-of-sight range"},
       {"anees_inertial", kReal, "", "ANEES of the inertial estimate (3 dof)"},
       {"anees_native", kReal, "",
        "ANEES in the estimator's native coordinates"},
       {"anis", kReal, "", "ANIS of the innovations (2 dof)"},
       {"nees_lo", kReal, "",
        "lower end of the two-sided 95 % chi-square band of the ANEES", false,
        none},
       {"nees_hi", kReal, "", "upper end of that band", false, none},
       {"nis_lo", kReal, "",
        "lower end of the two-sided 95 % chi-square band of the ANIS", false,
        none},
       {"nis_hi", kReal, "", "upper end of that band", false, none},
       {"range_err_rel_mean", kReal, "", "mean (r_hat - r) / r"},
       {"range_by_updates_mean_m", kReal, "m",
        "mean range change by the updates"},
       {"range_prediction_excess_mean_m", kReal, "m",
        "mean range change by the predictions beyond the true one"},
       {"range_err_rel_p25", kReal, "", "25th percentile of (r_hat - r) / r"},
       {"range_err_rel_median", kReal, "", "median of (r_hat - r) / r"},
       {"range_err_rel_p75", kReal, "", "75th percentile of (r_hat - r) / r"},
       {"crlb_bo_root_trace_m", kReal, "m",
        "root mean trace of the bearings-only bound"},
       {"nees_coverage", kReal, "",
        "share of the runs whose own NEES lies in the 95 % chi-square(3) "
        "interval of one NEES"},
       {"bound_ratio_median", kReal, "",
        "median over the runs of error / sqrt(trace CRLB)"},
       {"bound_ratio_p90", kReal, "", "90th percentile of that ratio"},
       {"bound_ratio_above10", kInteger, "", "runs whose ratio exceeds 10",
        true, by_tgo ? "" : "always in series_time.csv"},
       {"bound_ratio_runs", kInteger, "", "runs with a ratio", true,
        by_tgo ? "" : "always in series_time.csv"}}};
}

}  // namespace

const TableSchema& SeriesSchema(bool by_tgo) {
  static const TableSchema by_time = MakeSeriesSchema(false);
  static const TableSchema tgo = MakeSeriesSchema(true);
  return by_tgo ? tgo : by_time;
}

void AppendSeriesRows(Table& table, const std::string& variant,
                      const SeriesAggregate& aggregate, bool by_tgo,
                      int time_stride) {
  const int objects = aggregate.objects();
  for (int j = 0; j < objects; ++j) {
    const auto& cells = by_tgo ? aggregate.by_tgo(j) : aggregate.by_time(j);
    const std::string label = ObjectLabel(j, objects);
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (!by_tgo && k % static_cast<std::size_t>(time_stride) != 0) continue;
      const SeriesCell& c = cells[k];
      if (c.runs == 0) continue;
      table.Text(variant);
      table.Text(label);
      // A time-to-go bin is labelled by its centre.
      table.Real(by_tgo ? (k + 0.5) * aggregate.tgo_bin() : k * aggregate.dt());
      table.Integer(c.runs);
      table.Real(c.Rmse());
      table.Real(c.RootMeanBound());
      table.Real(c.RootMeanRangeBound());
      table.Real(c.Anees());
      table.Real(c.AneesNative());
      table.Real(c.Anis());
      for (const auto& [count, dof] :
           {std::pair{c.nees_count, 3}, std::pair{c.nis_count, 2}}) {
        if (count > 0) {
          const ChiSquareBand b = AverageChiSquareBand(dof, count);
          table.Real(b.lo);
          table.Real(b.hi);
        } else {
          table.Empty();
          table.Empty();
        }
      }
      table.Real(c.MeanRangeErrorRel());
      table.Real(c.MeanRangeByUpdates());
      table.Real(c.MeanRangePredictionExcess());
      table.Real(c.RangeErrorRelQuantile(0.25));
      table.Real(c.RangeErrorRelQuantile(0.5));
      table.Real(c.RangeErrorRelQuantile(0.75));
      table.Real(c.RootMeanBearingsOnlyBound());
      table.Real(c.NeesCoverage());
      table.Real(c.BoundRatioQuantile(0.5));
      table.Real(c.BoundRatioQuantile(0.9));
      if (by_tgo) {
        table.Integer(c.BoundRatiosAbove(10.0));
        table.Integer(static_cast<long long>(c.bound_ratio_values.size()));
      } else {
        table.Empty();
        table.Empty();
      }
    }
  }
}

}  // namespace avoidlab
