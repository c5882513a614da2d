#pragma once

// One track per object: wraps an Estimator into the paper's pipeline.
// Pre-run (Step 4): the filter runs open loop and every estimate is kept in
// F_I. Step 5-6: re-initialisation at the average of the pre-run estimates
// (eq 20-21) with P0 reset; for an estimator of a moving state, each
// pre-run estimate is first carried to the end of the pre-run by its own
// velocity estimate, and the velocity restarts at the current estimate.
// Step 7.2: a moving average of the last n inertial estimates (eq 27, corrected
// per docs/NOTES.md §1.4) feeds guidance.

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/estimators/estimator.h"

namespace avoidlab {

struct TrackOptions {
  double prerun_duration = 10.0;  // s, open-loop pre-run (Step 4)
  bool reinitialize = true;       // Steps 5-6 at the end of the pre-run
  int smoothing_window = 10;      // n of eq 27; 1 = no smoothing
  // eq 27 for a moving-state estimator: each of the n estimates carried to
  // now by the latest velocity estimate before the mean, as Step 5's
  // average is. false: the plain mean, which trails a moving object by
  // (n - 1) / 2 steps of its motion.
  bool smoothing_carries_velocity = false;
  // Use only every k-th bearing in the measurement update (1 = all). A
  // filter-side choice: the world's camera still takes every bearing.
  int update_every = 1;

  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "track"); }
};

class Track {
 public:
  enum class Phase { kUninitialized, kPrerun, kClosedLoop };

  Track(std::unique_ptr<Estimator> estimator, const TrackOptions& options);

  Phase phase() const { return phase_; }
  bool initialized() const { return phase_ != Phase::kUninitialized; }
  const Estimator& estimator() const { return *estimator_; }

  // Step 1-2 at the first sighting. `in_prerun` says whether the pre-run is
  // still going on (a late first sighting starts directly in closed loop).
  Status Initialize(const UavState& uav, const Bearing& first,
                    double range_guess, bool in_prerun);
  Status Predict(const UavMotion& motion);
  // Skips (returns Ok without updating) all but every update_every-th
  // bearing after the first sighting.
  Status Update(const UavState& uav, const Bearing& measurement);

  // Records the current inertial estimate once per step (after any update):
  // into the pre-run average or the smoothing window.
  void Record(const UavState& uav);
  // End of the pre-run: Steps 5-6 (if enabled), then closed loop.
  Status FinishPrerun(const UavState& uav);

  // Inertial estimate from the estimator now, and the smoothed one (eq 27).
  Eigen::Vector3d Current(const UavState& uav) const {
    return estimator_->InertialPosition(uav);
  }
  Eigen::Vector3d Smoothed() const;
  int prerun_samples() const { return prerun_count_; }
  // Whether the last Update call gave its bearing to the estimator (false
  // when update_every skipped it).
  bool last_bearing_used() const { return last_bearing_used_; }

  // Where the range estimate |p_hat - X| went since Initialize, split by
  // cause (the range-bias diagnostic, docs/estimators.md): the changes made
  // by the measurement updates, by the re-initialisation of Step 5, and
  // between them (the predictions, with the UAV where it is when the next
  // update or this call comes). With the range estimate at Initialize they
  // add up to the one at `uav`, the UAV now.
  struct RangeChanges {
    double by_prediction = 0.0;
    double by_updates = 0.0;
    double by_reinitialization = 0.0;
  };
  RangeChanges range_changes(const UavState& uav) const;

 private:
  double RangeEstimate(const UavState& uav) const;
  // Whether eq 27 carries the window to now (a moving state, on request).
  bool CarriesVelocity() const;
  // Runs `change` (an update or the re-initialisation) and books how it
  // moved the range estimate into `part`; what moved since the last
  // booking goes to the predictions.
  template <class Change>
  Status BookRangeChange(const UavState& uav, double RangeChanges::*part,
                         Change&& change);

  std::unique_ptr<Estimator> estimator_;
  TrackOptions options_;
  Phase phase_ = Phase::kUninitialized;
  Eigen::Vector3d prerun_sum_ = Eigen::Vector3d::Zero();
  // A moving state's pre-run: the sums of v_i and of v_i t_i, t_i the time
  // since Initialize of estimate i, so that the estimates carried to time t
  // sum to prerun_sum_ + t sum(v_i) - sum(v_i t_i).
  Eigen::Vector3d prerun_velocity_sum_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d prerun_velocity_time_sum_ = Eigen::Vector3d::Zero();
  double elapsed_ = 0.0;  // s since Initialize, the predictions' dt summed
  int prerun_count_ = 0;
  long long bearings_since_init_ = 0;  // for update_every
  bool last_bearing_used_ = false;
  RangeChanges range_changes_;
  double last_range_ = 0.0;  // range estimate after the last accounted change
  std::vector<Eigen::Vector3d> window_;  // ring buffer, allocated once
  // With smoothing_carries_velocity: each window entry's time (elapsed_),
  // and the latest recorded velocity estimate and time.
  std::vector<double> window_time_;
  Eigen::Vector3d last_velocity_ = Eigen::Vector3d::Zero();
  double last_time_ = 0.0;
  int window_next_ = 0;
  int window_count_ = 0;
  // What Smoothed() returns while the window is empty: the latest recorded
  // estimate, or the re-initialisation point right after FinishPrerun.
  Eigen::Vector3d last_estimate_ = Eigen::Vector3d::Zero();
};

}  // namespace avoidlab
