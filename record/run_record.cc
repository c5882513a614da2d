#include "avoidlab/record/run_record.h"

#include <algorithm>
#include <cmath>

#include "avoidlab/record/success_bands.h"

namespace avoidlab {

void TrackMetrics::DescribeColumns(RecordVisitor& v) {
  auto metric = [&v](std::string_view name, std::string_view unit,
                     std::string_view meaning, double& value,
                     double unmeasured = kNotMeasured) {
    v.Real({name, unit, meaning, Missing::kMetric, Statistic::kAllRuns,
            unmeasured},
           value);
  };
  metric("{o}_rmse_m", "m",
         "RMS inertial position error of the track's estimate over its "
         "closed-loop steps",
         rmse);
  metric("{o}_err_prerun_end_m", "m",
         "position error at the end of the pre-run", error_prerun_end);
  metric("{o}_err_tgo5_m", "m",
         "position error 5 s before the reference time (an obstacle's "
         "closest approach; the destination's arrival, or the end of the "
         "run)",
         error_tgo5);
  metric("{o}_err_closest_m", "m", "position error at the reference time",
         error_closest);
  metric("{o}_crlb_prerun_end_m", "m",
         "sqrt(trace) of the Cramér-Rao bound at the end of the pre-run",
         crlb_prerun_end);
  metric("{o}_crlb_tgo5_m", "m",
         "sqrt(trace) of the Cramér-Rao bound 5 s before the reference time",
         crlb_tgo5);
  metric("{o}_crlb_closest_m", "m",
         "sqrt(trace) of the Cramér-Rao bound at the reference time",
         crlb_closest);
  metric("{o}_crlb_bo_tgo5_m", "m",
         "sqrt(trace) of the bearings-only Cramér-Rao bound (no range-guess "
         "information) 5 s before the reference time; empty while the "
         "bearings alone leave it singular",
         crlb_bearings_only_tgo5);
  metric("{o}_crlb_bo_closest_m", "m",
         "the bearings-only bound at the reference time",
         crlb_bearings_only_closest);
  metric("{o}_anees", "",
         "mean inertial NEES e^T P^-1 e over the closed-loop steps", anees);
  metric("{o}_nees_coverage", "",
         "share of the closed-loop steps whose inertial NEES lies inside the "
         "two-sided 95 % chi-square(3) interval [0.216, 9.35]",
         nees_coverage);
  metric("{o}_anees_native", "",
         "mean NEES in the estimator's native coordinates", anees_native);
  metric("{o}_anis", "", "mean NIS of the track's updates", anis);
  metric("{o}_diverged", "",
         "1 when the run failed, the track froze, or its final error exceeds "
         "metrics.divergence_sigmas times its own sqrt(trace P); 0 "
         "otherwise; empty when the track never ran",
         diverged, /*unmeasured=*/1.0);
  metric("{o}_range_err_rel_tgo5", "",
         "relative range error (r_hat - r) / r 5 s before the reference time",
         range_error_rel_tgo5);
  metric("{o}_range_err_rel_closest", "",
         "relative range error at the reference time", range_error_rel_closest);
  metric("{o}_range_err_tgo5_m", "m", "range error r_hat - r 5 s to go",
         range_error_tgo5);
  metric("{o}_range_start_tgo5_m", "m",
         "the part of that error present at the track's first sample plus "
         "the Step 5 re-initialisation",
         range_start_tgo5);
  metric("{o}_range_by_updates_tgo5_m", "m",
         "the part the measurement updates added since the first sample",
         range_by_updates_tgo5);
  metric("{o}_range_prediction_excess_tgo5_m", "m",
         "the part the predictions added beyond the true range change",
         range_prediction_excess_tgo5);
  metric("{o}_vel_err_tgo5_mps", "m/s",
         "velocity error |v_hat - v| 5 s before the reference time (a "
         "still-object track's v_hat is 0); empty for the destination",
         velocity_error_tgo5);
  metric("{o}_cpa_miss_err_tgo5_m", "m",
         "the miss distance of the closest point of approach predicted from "
         "the estimate (straight lines from now) minus the one predicted from "
         "the truth, 5 s before the reference time",
         cpa_miss_error_tgo5);
  metric("{o}_cpa_time_err_tgo5_s", "s",
         "the same for the time to that closest point of approach",
         cpa_time_error_tgo5);
  metric("{o}_cpa_miss_nees_tgo5", "",
         "the miss-distance error squared over its variance under the "
         "track's 6x6 covariance of position and velocity (first order)",
         cpa_miss_nees_tgo5);
  EachIndex(v, RecordGroup::kSigma, 3, [&](int k) {
    EachIndex(v, RecordGroup::kComponent, 3, [&](int c) {
      metric("{o}_within{k}sigma_x{c}", "",
             "share of closed-loop steps whose native error component c is "
             "within k of its own sigma sqrt(P_cc) (paper Figs 11-12)",
             within_sigma[k][c]);
    });
  });
}

void EpisodeResult::DescribeColumns(RecordVisitor& v) {
  IntegerMember(v,
                {"run",
                 "run index i: every random number of the run comes "
                 "from (seed, i)",
                 ColumnFile::kBoth},
                run);
  ChoiceMember(v, "status",
               "ok; failed (a numerical failure, see reason and "
               "failure_code); timeout (still flying at sim.time_limit)",
               kRunStatusNames, status);
  v.Real({"final_time_s", "s", "time of the last step", Missing::kMeasured,
          Statistic::kFlights},
         final_time);
  IntegerMember(v, {"steps", "steps flown"}, steps);
  v.Real({"destination_miss_m", "m",
          "M: the closest distance of the UAV's path to the destination",
          Missing::kMeasured, Statistic::kFlights},
         destination_miss);
  EachElement(v, RecordGroup::kObstacle, obstacles,
              [&](ObstacleOutcome& o, int) {
                v.Real({"D{i}_m", "m",
                        "D_i: the closest approach to obstacle i over the "
                        "whole flight"},
                       o.closest_approach);
                v.DerivedReal({"D{i}_over_d", "", "D_i / d_i",
                               Missing::kMeasured, Statistic::kFlights},
                              o.closest_approach / o.safety_radius);
                v.Real({"t_closest{i}_s", "s", "time of that closest approach"},
                       o.time_of_closest_approach);
                v.Real({"est_err_at_closest{i}_m", "m",
                        "|smoothed estimate - truth| of obstacle i at the "
                        "step nearest its closest approach; empty without an "
                        "estimate there",
                        Missing::kEstimate, Statistic::kFlights},
                       o.estimate_error_at_closest);
                v.Real({"range_err_at_closest{i}_m", "m",
                        "range error |estimate - X| - |obstacle - X| of that "
                        "estimate",
                        Missing::kEstimate, Statistic::kFlights},
                       o.range_error_at_closest);
              });
  EachElement(v, RecordGroup::kObject, tracks, [&](TrackOutcome& t, int) {
    v.Real({"prerun_range_err_{object}", "",
            "relative range error (r_hat - r) / r of the track right after "
            "the pre-run re-initialisation; empty when it was not "
            "re-initialised (track.prerun_duration = 0, sim.belief = truth, "
            "or the run ended first)",
            Missing::kEstimate, Statistic::kFlights},
           t.prerun_range_error);
  });
  EachElement(v, RecordGroup::kObstacle, obstacles,
              [&](ObstacleOutcome&, int i) {
                EachIndex(v, RecordGroup::kBand, kBandCount, [&](int b) {
                  v.DerivedFlag({"S{b}_obstacle{i}",
                                 "1 when the run is inside band S-b for "
                                 "obstacle i (paper Table 1; never for a "
                                 "failed run)"},
                                BandSuccess(*this, b + 1, i));
                });
              });
  EachIndex(v, RecordGroup::kBand, kBandCount, [&](int b) {
    v.DerivedFlag({"S{b}_all", "1 when inside band S-b for every obstacle"},
                  BandSuccess(*this, b + 1, -1));
  });
  IntegerMember(v,
                {"saturated_steps",
                 "steps whose guidance command exceeded the acceleration "
                 "limit"},
                saturated_steps);
  IntegerMember(v,
                {"track_failures",
                 "tracks that failed and froze (sim.on_track_failure = "
                 "freeze_track)"},
                track_failures);
  v.Text({"reason", "why the run failed or timed out"}, reason);
  v.Text({"track_failure_reason", "the first frozen track's failure"},
         track_failure_reason);
  ChoiceMember(v, "failure_code",
               "the stable code of a failed run's failure; empty otherwise",
               kFailureCodeNames, failure_code, status == RunStatus::kFailed);
  EachElement(v, RecordGroup::kObstacle, obstacles,
              [&](ObstacleOutcome& o, int) {
                v.Real({"d{i}_m", "m", "d_i: the safety radius of obstacle i",
                        Missing::kNever},
                       o.safety_radius);
              });
  v.Real({"arrival_time_s", "s",
          "when the UAV came inside sim.arrival_radius of the destination "
          "(estimation and guidance stop there); empty if it never did",
          Missing::kEstimate},
         arrival_time);
  v.WithOptional(OptionalColumns::kMetrics, has_metrics, [&] {
    EachElement(v, RecordGroup::kObject, tracks,
                [&](TrackOutcome& t, int) { t.metrics.DescribeColumns(v); });
  });
  // The detect-and-avoid measures, after every earlier column (the metric
  // ones included), so earlier files keep their columns' places.
  EachElement(v, RecordGroup::kObstacle, obstacles,
              [&](ObstacleOutcome& o, int) {
                v.Real({"hsep_min{i}_m", "m",
                        "the smallest horizontal separation from obstacle i "
                        "over the whole flight",
                        Missing::kMeasured, Statistic::kFlights},
                       o.min_horizontal_separation);
                v.Real({"nmac{i}", "",
                        "1 when the UAV entered obstacle i's near-mid-air-"
                        "collision volume (scenario.nmac), else 0",
                        Missing::kMeasured, Statistic::kFlights},
                       o.nmac);
                v.Real({"commit{i}_s", "s",
                        "the first time guidance steered to avoid obstacle "
                        "i; empty if it never did",
                        Missing::kEstimate, Statistic::kFlights},
                       o.commit_time);
                v.Real({"commit_cpa_miss_err{i}_m", "m",
                        "then: the miss distance of the closest point of "
                        "approach predicted from guidance's belief (its "
                        "position, and its velocity unless "
                        "guidance.relative_velocity = false; straight "
                        "lines) minus the one predicted from the truth",
                        Missing::kEstimate, Statistic::kFlights},
                       o.commit_cpa_miss_error);
                v.Real({"commit_cpa_time_err{i}_s", "s",
                        "the same for the time to that closest point",
                        Missing::kEstimate, Statistic::kFlights},
                       o.commit_cpa_time_error);
              });
  v.DerivedReal(
      {"nmac_any", "", "1 when the UAV entered any obstacle's NMAC volume",
       Missing::kMeasured, Statistic::kFlights},
      AnyNmac(*this));
  v.DerivedReal({"first_avoidance_s", "s",
                 "the first time guidance steered to avoid any obstacle "
                 "(the earliest commit{i}_s); empty if it never did",
                 Missing::kEstimate, Statistic::kFlights},
                FirstAvoidanceTime(*this));
  v.Real({"extra_path_m", "m",
          "path flown (the integral of the UAV's speed) to its closest "
          "approach to the destination minus the straight line from the "
          "start to that point",
          Missing::kMeasured, Statistic::kFlights},
         extra_path);
  v.Real({"extra_time_s", "s",
          "time to the closest approach to the destination minus that "
          "straight line at the initial speed",
          Missing::kMeasured, Statistic::kFlights},
         extra_time);
  // The data association's measures, after every earlier column.
  v.WithOptional(OptionalColumns::kAssociation, has_association, [&] {
    AssociationOutcome& a = association;
    IntegerMember(v, {"assoc_frames", "camera frames the associator saw"},
                  a.frames);
    IntegerMember(
        v,
        {"assoc_false_alarms", "false alarms among those frames' detections"},
        a.false_alarms);
    v.Real({"assoc_correct_share", "",
            "of the frames a real object's track took a detection (pda: its "
            "heaviest), the share that was that object's own; empty if none",
            Missing::kEstimate, Statistic::kFlights},
           a.correct_share);
    IntegerMember(v, {"false_tracks", "tracks confirmed from a false alarm"},
                  a.false_tracks);
    IntegerMember(v,
                  {"deleted_tracks",
                   "tracks deleted after association.delete_after_misses "
                   "frames without a detection"},
                  a.deleted_tracks);
    IntegerMember(v,
                  {"track_swaps",
                   "times a track's detection (pda, jpda: its heaviest) came "
                   "from another real object than its previous one did"},
                  a.swaps);
    IntegerMember(
        v,
        {"missed_objects", "obstacles that no confirmed track ever followed"},
        a.missed_objects);
    v.Real({"first_track_s", "s",
            "when the first track of an obstacle was confirmed; empty if "
            "never",
            Missing::kEstimate, Statistic::kFlights},
           a.first_track_time);
    v.Real({"ospa_mean_m", "m",
            "the OSPA distance between the confirmed obstacle tracks and the "
            "true obstacles (association.ospa_cutoff_m, ospa_order), "
            "averaged over the camera frames",
            Missing::kEstimate, Statistic::kFlights},
           a.ospa_mean);
  });

  // timing.csv
  v.Real({"run_cpu_s", "s", "CPU time of the run on its worker thread",
          Missing::kNever, Statistic::kNone, 0.0, ColumnFile::kTiming,
          CellFormat::kFixed6},
         run_cpu_seconds);
  v.Real({"estimator_s", "s",
          "wall time of the run's estimator calls (measurement step and "
          "time update)",
          Missing::kNever, Statistic::kNone, 0.0, ColumnFile::kTiming,
          CellFormat::kFixed6},
         estimator_seconds);
  IntegerMember(
      v, {"track_steps", "track-steps those calls served", ColumnFile::kTiming},
      track_steps);
  v.DerivedReal(
      {"estimator_us_per_track_step", "us",
       "estimator_s / track_steps (0 without track-steps)", Missing::kNever,
       Statistic::kNone, 0.0, ColumnFile::kTiming, CellFormat::kFixed4},
      track_steps > 0
          ? 1e6 * estimator_seconds / static_cast<double>(track_steps)
          : 0.0);
}

bool BandSuccess(const EpisodeResult& result, int band, int obstacle) {
  if (result.status == RunStatus::kFailed) return false;
  auto one = [&](const ObstacleOutcome& o) {
    return InSuccessBand(band, o.closest_approach, o.safety_radius,
                         result.destination_miss);
  };
  if (obstacle >= 0) {
    return one(result.obstacles[static_cast<std::size_t>(obstacle)]);
  }
  for (const ObstacleOutcome& o : result.obstacles) {
    if (!one(o)) return false;
  }
  return true;
}

double AnyNmac(const EpisodeResult& result) {
  bool unknown = false;
  for (const ObstacleOutcome& o : result.obstacles) {
    if (o.nmac == 1.0) return 1.0;
    unknown = unknown || std::isnan(o.nmac);
  }
  return unknown ? kNaN : 0.0;
}

double FirstAvoidanceTime(const EpisodeResult& result) {
  double first = kNaN;
  for (const ObstacleOutcome& o : result.obstacles) {
    first = std::fmin(first, o.commit_time);  // fmin skips a NaN
  }
  return first;
}

bool Measured(const EpisodeResult& result) {
  return !(result.status == RunStatus::kFailed &&
           result.failure_code == FailureCode::kException);
}

namespace {

// Sets every measured, estimated and metric value to its column's
// unmeasured value; the integers, texts and the scenario's values stay.
class UnmeasuredFill final : public ColumnWalker {
 public:
  explicit UnmeasuredFill(int obstacles) : obstacles_(obstacles) {}
  void Integer(const IntegerColumn&, long long&) override {}
  void Real(const RealColumn& column, double& value) override {
    if (column.missing != Missing::kNever) value = column.unmeasured;
  }
  void Text(const TextColumn&, std::string&) override {}
  void Choice(const ChoiceColumn&, int&, bool) override {}
  void DerivedReal(const RealColumn&, double) override {}
  void DerivedFlag(const FlagColumn&, bool) override {}
  void WithOptional(OptionalColumns, bool& present,
                    const std::function<void()>& columns) override {
    if (present) columns();
  }

 private:
  long long GroupSize(RecordGroup group) override {
    return group == RecordGroup::kObject ? obstacles_ + 1 : obstacles_;
  }
  int obstacles_;
};

}  // namespace

EpisodeResult UnmeasuredRun(std::uint64_t run, int obstacles,
                            double safety_radius, bool with_metrics,
                            std::string reason) {
  EpisodeResult r;
  r.run = run;
  r.status = RunStatus::kFailed;
  r.failure_code = FailureCode::kException;
  r.reason = std::move(reason);
  r.has_metrics = with_metrics;
  UnmeasuredFill fill(obstacles);
  r.DescribeColumns(fill);
  for (ObstacleOutcome& o : r.obstacles) o.safety_radius = safety_radius;
  return r;
}

}  // namespace avoidlab
