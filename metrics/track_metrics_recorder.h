#pragma once

// The episode observer behind metrics.enabled: at every step, for every
// running track, the position error (norm, along the line of sight, cross
// range), NEES in the inertial frame and in the estimator's native
// coordinates, NIS of this step's update, the sigma-bound ratios of the
// paper's Figs 11-12, and the Cramér-Rao bound of the bearings received so
// far. At the end of the run it condenses them into named per-run values.
// Only sim sees the truth; this observer is where it meets the estimates.

#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode_step.h"
#include "avoidlab/metrics/cramer_rao.h"
#include "avoidlab/metrics/posterior_cramer_rao.h"
#include "avoidlab/record/track_sample.h"

namespace avoidlab {

class TrackMetricsRecorder final : public EpisodeObserver {
 public:
  // The Cramér-Rao bound's range information comes from the world's
  // range-guess distribution (config.scenario.range_guess_error), not from
  // any estimator's beliefs, so every estimator flying the same world is
  // measured against the same bound.
  explicit TrackMetricsRecorder(const Config& config);

  void OnStep(const EpisodeStep& step) override;
  void OnEnd(const EpisodeResult& result) override;

  // After OnEnd: the per-run values of every track into `result` (its
  // TrackOutcome::metrics; has_metrics set), and the per-step series.
  void StoreMetrics(EpisodeResult& result) const;
  RunSeries TakeSeries() { return std::move(series_); }

 private:
  const Config& config_;
  // The two-sided 95 % interval of one chi-square(3) NEES.
  double nees_lo_, nees_hi_;
  RunSeries series_;
  std::vector<TrackMetrics> metrics_;  // per object
  // Per object: the bound's information with the range guess, and from the
  // bearings alone.
  std::vector<BearingFisherInformation> information_, bearings_only_;
  // Per moving obstacle, the posterior bound (posterior_cramer_rao.h)
  // instead, and the time of its last step.
  std::vector<PosteriorFisherInformation> posterior_;
  std::vector<double> posterior_time_;
  Scenario start_;  // the encounter at its first step
  std::vector<char> seen_;
  std::vector<char> frozen_;  // froze after a failure (freeze_track)
  // Per object, at its track's first sample: the true range and the
  // track's range changes, the origin of the range-bias split.
  struct RangeOrigin {
    bool set = false;
    double range = 0.0;
    Track::RangeChanges changes;
  };
  std::vector<RangeOrigin> range_origin_;
};

}  // namespace avoidlab
