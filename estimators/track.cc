#include "avoidlab/estimators/track.h"

#include <algorithm>
#include <utility>

namespace avoidlab {

void TrackOptions::DescribeFields(FieldVisitor& v) {
  v.Real({"prerun_duration", NonNegative(), "s",
          "Open-loop pre-run of the filter before guidance starts, Step 4 "
          "(paper: 10)."},
         prerun_duration);
  v.Boolean({"reinitialize",
             "At the end of the pre-run, restart the filter at the average "
             "of the pre-run inertial estimates with P0 reset, Steps 5-6, "
             "eq 20-21 (paper: yes); a moving-state filter's estimates are "
             "carried to the end of the pre-run by their velocities, and "
             "its velocity restarts at the current estimate."},
            reinitialize);
  IntegerMember(v,
                {"smoothing_window", 1, 1000,
                 "n of eq 27: guidance sees the mean of the last n inertial "
                 "estimates (docs/NOTES.md §1.4; paper: 10; 1 = no smoothing).",
                 OnRequest(SearchLinear(1, 50))},
                smoothing_window);
  IntegerMember(v,
                {"update_every", 1, 1000,
                 "The filter uses only every k-th bearing after the first "
                 "sighting in its measurement update (1 = every bearing; the "
                 "world's camera is unchanged).",
                 OnRequest(SearchLinear(1, 10))},
                update_every);
  v.Boolean({"smoothing_carries_velocity",
             "eq 27 for an estimator of a moving state: each of the last n "
             "estimates is carried to now by the latest velocity estimate "
             "before the mean, as the Step 5 average is; false: the plain "
             "mean (the paper), which trails a moving object by (n - 1) / 2 "
             "steps of its motion. No effect on a still-object state."},
            smoothing_carries_velocity);
}

Track::Track(std::unique_ptr<Estimator> estimator, const TrackOptions& options)
    : estimator_(std::move(estimator)),
      options_(options),
      // Sized once; at least one slot even for options that fail Validate().
      window_(static_cast<std::size_t>(std::max(1, options.smoothing_window)),
              Eigen::Vector3d::Zero()),
      window_time_(options.smoothing_carries_velocity ? window_.size() : 0,
                   0.0) {}

Status Track::Initialize(const UavState& uav, const Bearing& first,
                         double range_guess, bool in_prerun) {
  if (Status s = estimator_->Initialize(uav, first, range_guess); !s.ok()) {
    return s;
  }
  prerun_sum_.setZero();
  prerun_velocity_sum_.setZero();
  prerun_velocity_time_sum_.setZero();
  elapsed_ = 0.0;
  prerun_count_ = 0;
  bearings_since_init_ = 0;
  last_bearing_used_ = false;
  range_changes_ = {};
  last_range_ = RangeEstimate(uav);
  window_next_ = 0;
  window_count_ = 0;
  last_estimate_ = estimator_->InertialPosition(uav);
  phase_ = in_prerun ? Phase::kPrerun : Phase::kClosedLoop;
  return Status::Ok();
}

double Track::RangeEstimate(const UavState& uav) const {
  return (estimator_->InertialPosition(uav) - uav.position).norm();
}

template <class Change>
Status Track::BookRangeChange(const UavState& uav, double RangeChanges::*part,
                              Change&& change) {
  const double before = RangeEstimate(uav);
  range_changes_.by_prediction += before - last_range_;
  last_range_ = before;
  if (Status s = change(); !s.ok()) return s;
  last_range_ = RangeEstimate(uav);
  range_changes_.*part += last_range_ - before;
  return Status::Ok();
}

Track::RangeChanges Track::range_changes(const UavState& uav) const {
  RangeChanges changes = range_changes_;
  // The predictions since the last accounted change, at the UAV now.
  if (initialized()) changes.by_prediction += RangeEstimate(uav) - last_range_;
  return changes;
}

Status Track::Predict(const UavMotion& motion) {
  if (!initialized()) return Status::Error("track: not initialized");
  elapsed_ += motion.dt;
  return estimator_->Predict(motion);
}

Status Track::Update(const UavState& uav, const Bearing& measurement) {
  if (!initialized()) return Status::Error("track: not initialized");
  ++bearings_since_init_;
  last_bearing_used_ =
      bearings_since_init_ % std::max(1, options_.update_every) == 0;
  if (!last_bearing_used_) return Status::Ok();
  return BookRangeChange(uav, &RangeChanges::by_updates,
                         [&] { return estimator_->Update(uav, measurement); });
}

void Track::Record(const UavState& uav) {
  if (!initialized()) return;
  // eq 20: the estimate projected into F_I.
  last_estimate_ = estimator_->InertialPosition(uav);
  if (phase_ == Phase::kPrerun) {
    prerun_sum_ += last_estimate_;
    if (estimator_->state() == EstimatedState::kPositionVelocity) {
      const Eigen::Vector3d v = estimator_->InertialVelocity(uav);
      prerun_velocity_sum_ += v;
      prerun_velocity_time_sum_ += elapsed_ * v;
    }
    ++prerun_count_;
    return;
  }
  window_[static_cast<std::size_t>(window_next_)] = last_estimate_;
  if (CarriesVelocity()) {
    window_time_[static_cast<std::size_t>(window_next_)] = elapsed_;
    last_velocity_ = estimator_->InertialVelocity(uav);
    last_time_ = elapsed_;
  }
  const int size = static_cast<int>(window_.size());
  window_next_ = (window_next_ + 1) % size;
  window_count_ = std::min(window_count_ + 1, size);
}

Status Track::FinishPrerun(const UavState& uav) {
  // Nothing to finish for a track that is not in its pre-run (not yet seen,
  // or first seen after the pre-run ended).
  if (phase_ != Phase::kPrerun) return Status::Ok();
  if (options_.reinitialize && prerun_count_ > 0) {
    // eq 21: restart at the average of the pre-run estimates (Step 5); the
    // estimator resets P0 (Step 6). A moving state's estimates are averaged
    // where their velocities carry them now.
    const bool moving =
        estimator_->state() == EstimatedState::kPositionVelocity;
    const Eigen::Vector3d mean =
        moving
            ? Eigen::Vector3d((prerun_sum_ + elapsed_ * prerun_velocity_sum_ -
                               prerun_velocity_time_sum_) /
                              prerun_count_)
            : Eigen::Vector3d(prerun_sum_ / prerun_count_);
    if (Status s = BookRangeChange(
            uav, &RangeChanges::by_reinitialization,
            [&] {
              return moving ? estimator_->ReinitializeState(
                                  uav, mean, estimator_->InertialVelocity(uav))
                            : estimator_->Reinitialize(uav, mean);
            });
        !s.ok()) {
      return s;
    }
    last_estimate_ = mean;
  } else {
    last_estimate_ = estimator_->InertialPosition(uav);
  }
  window_next_ = 0;
  window_count_ = 0;
  phase_ = Phase::kClosedLoop;
  return Status::Ok();
}

Eigen::Vector3d Track::Smoothed() const {
  // eq 27 with the last n estimates (docs/NOTES.md §1.4): while fewer than n
  // have been recorded, the mean of those; before any, the last estimate
  // (Initialize, pre-run Record, or the re-initialisation point of
  // FinishPrerun).
  if (window_count_ == 0) return last_estimate_;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < window_count_; ++i) {
    sum += window_[static_cast<std::size_t>(i)];
  }
  if (!CarriesVelocity()) return sum / window_count_;
  // mean_i (p_i + v (t - t_i)) = mean_i p_i + v (t - mean_i t_i).
  double time_sum = 0.0;
  for (int i = 0; i < window_count_; ++i) {
    time_sum += window_time_[static_cast<std::size_t>(i)];
  }
  return sum / window_count_ +
         (last_time_ - time_sum / window_count_) * last_velocity_;
}

bool Track::CarriesVelocity() const {
  return options_.smoothing_carries_velocity &&
         estimator_->state() == EstimatedState::kPositionVelocity;
}

}  // namespace avoidlab
