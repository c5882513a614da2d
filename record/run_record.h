#pragma once

// The run record: everything one run of a study yields, one row of
// runs.csv (and of timing.csv). Its columns are declared once, by
// EpisodeResult::DescribeColumns (record/record_visitor.h); runs.csv,
// timing.csv, the binary codec, the record of a run that measured nothing,
// the statistics of summary.json and the column table of docs/outputs.md
// are all made from that declaration. Adding a per-run quantity is one
// member here and one line in DescribeColumns.

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/not_a_number.h"
#include "avoidlab/common/status.h"
#include "avoidlab/record/record_visitor.h"
#include "avoidlab/record/track_sample.h"

namespace avoidlab {

enum class RunStatus { kOk = 0, kFailed = 1, kTimeout = 2 };
inline constexpr std::array<std::string_view, 3> kRunStatusNames = {
    "ok", "failed", "timeout"};

// What happened at obstacle i.
struct ObstacleOutcome {
  double safety_radius = 0.0;     // d_i [m]
  double closest_approach = 0.0;  // D_i over the whole flight [m]
  double time_of_closest_approach = 0.0;
  // |smoothed estimate - truth| at the step nearest the closest approach.
  double estimate_error_at_closest = 0.0;
  // Range error of the guidance belief at that step, (|est-X| - |ob-X|) [m].
  double range_error_at_closest = 0.0;
  // Detect-and-avoid measures: the smallest horizontal separation over the
  // flight [m]; 1 when the UAV entered the obstacle's NMAC volume
  // (scenario.nmac), else 0.
  double min_horizontal_separation = 0.0;
  double nmac = 0.0;
  // The first step guidance steered to avoid this obstacle [s], and the
  // error of the closest point of approach it predicted then from its
  // belief against the one the truth predicts (miss [m], time [s]); NaN
  // when guidance never avoided it.
  double commit_time = kNaN;
  double commit_cpa_miss_error = kNaN;
  double commit_cpa_time_error = kNaN;
};

// The per-run values of one track (metrics.enabled), condensed from its
// per-step samples by the track metrics (metrics/track_metrics_recorder.h).
// NaN where not available.
struct TrackMetrics {
  double rmse = kNaN;
  double error_prerun_end = kNaN, error_tgo5 = kNaN, error_closest = kNaN;
  double crlb_prerun_end = kNaN, crlb_tgo5 = kNaN, crlb_closest = kNaN;
  double crlb_bearings_only_tgo5 = kNaN, crlb_bearings_only_closest = kNaN;
  double anees = kNaN, anees_native = kNaN, anis = kNaN;
  // The share of closed-loop steps whose NEES lies inside the two-sided
  // 95 % chi-square(3) interval of a single NEES.
  double nees_coverage = kNaN;
  double diverged = kNaN;  // 1 or 0; NaN when the track never ran
  double range_error_rel_tgo5 = kNaN, range_error_rel_closest = kNaN;
  double range_error_tgo5 = kNaN, range_start_tgo5 = kNaN;
  double range_by_updates_tgo5 = kNaN, range_prediction_excess_tgo5 = kNaN;
  // An obstacle's motion 5 s before its closest approach: the velocity
  // error, and the error of the closest point of approach predicted from
  // the estimate (miss distance and time) with the miss error's NEES.
  double velocity_error_tgo5 = kNaN;
  double cpa_miss_error_tgo5 = kNaN, cpa_time_error_tgo5 = kNaN;
  double cpa_miss_nees_tgo5 = kNaN;
  // within_sigma[k - 1][c]: the share of closed-loop steps with |native
  // error_c| <= k sqrt(P_cc).
  double within_sigma[3][3] = {
      {kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}};

  void DescribeColumns(RecordVisitor& v);
};

// What happened to the track of object j (obstacles first, then the
// destination).
struct TrackOutcome {
  // (r_hat - r) / r right after the pre-run re-initialisation; NaN when
  // the track was not re-initialised.
  double prerun_range_error = std::numeric_limits<double>::quiet_NaN();
  TrackMetrics metrics;  // with EpisodeResult::has_metrics
};

// The data association's measures over a run (association.method = gnn or
// pda): scored against the camera's labels, which the tracker never reads.
struct AssociationOutcome {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  long long frames = 0;        // camera frames the associator saw
  long long false_alarms = 0;  // false alarms among their detections
  // Of the frames a track of a real object took a detection (for pda, its
  // heaviest one): the share that was that object's own.
  double correct_share = kNaN;
  long long false_tracks = 0;    // tracks confirmed from a false alarm
  long long deleted_tracks = 0;  // tracks deleted after their misses
  // A track's detection came from another real object than its last one.
  long long swaps = 0;
  int missed_objects = 0;          // obstacles no confirmed track ever followed
  double first_track_time = kNaN;  // first confirmed obstacle track [s]
  double ospa_mean = kNaN;         // mean OSPA over the frames [m]
};

struct EpisodeResult {
  std::uint64_t run = 0;
  RunStatus status = RunStatus::kOk;
  std::string reason;  // why a run failed or timed out
  FailureCode failure_code = FailureCode::kNone;  // of a failed run
  double final_time = 0.0;
  long long steps = 0;
  std::vector<ObstacleOutcome> obstacles;
  double destination_miss = 0.0;     // M [m]
  std::vector<TrackOutcome> tracks;  // one per object
  long long saturated_steps = 0;
  // With sim.on_track_failure = freeze_track: how many tracks failed and
  // froze, and the first failure's reason.
  int track_failures = 0;
  std::string track_failure_reason;
  // When the UAV came inside sim.arrival_radius (NaN if it never did).
  double arrival_time = std::numeric_limits<double>::quiet_NaN();
  // The cost of avoiding, at the UAV's closest approach to the
  // destination: the path flown there (the integral of the speed) minus
  // the straight line from the start to that point [m], and the time taken
  // minus that line at the initial speed [s].
  double extra_path = 0.0;
  double extra_time = 0.0;
  // The tracks' metrics were measured (metrics.enabled).
  bool has_metrics = false;
  // The detections were associated (association.method = gnn, pda or jpda).
  bool has_association = false;
  AssociationOutcome association;

  // With metrics.enabled, the per-step series, which the Monte Carlo layer
  // folds into its aggregates in run order and releases. Not a column.
  std::shared_ptr<RunSeries> series;

  // CPU time of the run on its worker thread, the wall time of its
  // estimator calls (timed with the steady clock) and the number of
  // track-steps they served. Not deterministic: timing.csv, never
  // runs.csv.
  double run_cpu_seconds = 0.0;
  double estimator_seconds = 0.0;
  long long track_steps = 0;

  int obstacle_count() const { return static_cast<int>(obstacles.size()); }

  // Every column, in runs.csv order, then the timing.csv ones.
  void DescribeColumns(RecordVisitor& v);
};

// Success of band `band` (1..5) for obstacle i, or for all obstacles at once
// (`obstacle` = -1). A run that failed is never a success.
bool BandSuccess(const EpisodeResult& result, int band, int obstacle);

// A run of a study with `obstacles` obstacles of safety radius
// `safety_radius` that ended in an exception and measured nothing: status
// failed with code exception and `reason`; every measured or estimated
// value NaN (or its column's declared unmeasured value: such a track
// counts as diverged); `with_metrics` gives it metric columns.
EpisodeResult UnmeasuredRun(std::uint64_t run, int obstacles,
                            double safety_radius, bool with_metrics,
                            std::string reason);

// 1 when the run entered any obstacle's NMAC volume; else NaN when an
// obstacle's is unknown (a run that measured nothing, a replayed object
// without truth); else 0.
double AnyNmac(const EpisodeResult& result);

// The earliest commit time over the obstacles; NaN when guidance never
// avoided one.
double FirstAvoidanceTime(const EpisodeResult& result);

// False for a run that ended in an exception (it measured nothing).
bool Measured(const EpisodeResult& result);

}  // namespace avoidlab
