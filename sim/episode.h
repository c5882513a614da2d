#pragma once

// Episode (docs/design.md, One closed-loop step): scenario, plant -> camera ->
// one track per object -> guidance -> plant. Only this layer sees the truth;
// metrics compare the truth with the estimates.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "common/status.h"
#include "estimators/track.h"
#include "guidance/guidance.h"
#include "plant/scenario.h"
#include "sim/config.h"
#include "sim/measurement_source.h"
#include "sim/metrics/track_series.h"

namespace avoidlab {

enum class RunStatus { kOk = 0, kFailed = 1, kTimeout = 2 };
inline constexpr std::array<std::string_view, 3> kRunStatusNames = {
    "ok", "failed", "timeout"};

struct ObstacleOutcome {
  double safety_radius = 0.0;
  double closest_approach = 0.0;  // D_i over the whole flight [m]
  double time_of_closest_approach = 0.0;
  // |smoothed estimate - truth| at the step nearest the closest approach.
  double estimate_error_at_closest = 0.0;
  // Range error of the guidance belief at that step, (|est-X| - |ob-X|) [m].
  double range_error_at_closest = 0.0;
};

struct EpisodeResult {
  std::uint64_t run = 0;
  RunStatus status = RunStatus::kOk;
  std::string reason;  // why a run failed or timed out
  FailureCode failure_code = FailureCode::kNone;  // of a failed run
  double final_time = 0.0;
  long long steps = 0;
  std::vector<ObstacleOutcome> obstacles;
  double destination_miss = 0.0;  // M [m]
  // Relative range error (r_hat - r)/r of each object's estimate right after
  // the pre-run re-initialisation (obstacles first, then the destination).
  std::vector<double> prerun_range_error;
  long long saturated_steps = 0;
  // With sim.on_track_failure = freeze_track: how many tracks failed and
  // froze, and the first failure's reason.
  int track_failures = 0;
  std::string track_failure_reason;
  // When the UAV came inside sim.arrival_radius (NaN if it never did).
  double arrival_time = std::numeric_limits<double>::quiet_NaN();

  // With metrics.enabled: the per-run track metrics as one ordered list of
  // named values (runs.csv columns), and the per-step series, which the
  // Monte Carlo layer folds into its aggregates in run order and releases.
  RunMetrics metrics;
  std::shared_ptr<RunSeries> series;
  // CPU time of the run on its worker thread, the wall time of its
  // estimator calls (track bank Step and Predict, timed with the steady
  // clock, which costs far less than a CPU-clock read per call) and the
  // number of track-steps they served. Not deterministic: written to
  // timing.csv, never to runs.csv.
  double run_cpu_seconds = 0.0;
  double estimator_seconds = 0.0;
  long long track_steps = 0;
};

// Receives every step of an episode (for `avoidlab run` traces).
struct EpisodeStep {
  double t = 0.0;
  bool closed_loop = false;
  const Scenario* scenario = nullptr;
  const UavState* uav = nullptr;
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  const std::vector<Track>* tracks = nullptr;
  // Per track: whether its estimator took a bearing at this step, and
  // whether it froze after a failure (sim.on_track_failure = freeze_track).
  std::span<const char> updated;
  std::span<const char> frozen;
  // This step's bearings, one slot per object (empty span: no measurement
  // instant, or tracking has stopped).
  std::span<const std::optional<Sighting>> sightings;
  bool tracking = false;  // the tracks still run (not arrived, not truth)
  const std::vector<ObstacleBelief>* obstacle_beliefs = nullptr;
  Eigen::Vector3d destination_belief = Eigen::Vector3d::Zero();
  const GuidanceDecision* decision = nullptr;  // null during the pre-run
};

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  // Before the first step (also when the run fails before it).
  virtual void OnStart(const Scenario& /*scenario*/) {}
  virtual void OnStep(const EpisodeStep& step) = 0;
  // After the last step, with the run's result.
  virtual void OnEnd(const EpisodeResult& /*result*/) {}
};

// Runs episode `run` of the study with seed `seed`. Never throws for a
// numerical failure: that comes back as RunStatus::kFailed with a reason.
EpisodeResult RunEpisode(const Config& config, std::uint64_t seed,
                         std::uint64_t run,
                         EpisodeObserver* observer = nullptr);

// Success of band `band` (1..5) for obstacle i, or for all obstacles at once
// (`obstacle` = -1). A run that failed is never a success.
bool BandSuccess(const EpisodeResult& result, int band, int obstacle);

}  // namespace avoidlab
