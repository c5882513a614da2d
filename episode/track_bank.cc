#include "avoidlab/episode/track_bank.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/episode/estimator_fault_seam.h"
#include "avoidlab/estimators/estimator_registry.h"

namespace avoidlab {

std::vector<std::string> ObjectNames(const Scenario& scenario) {
  std::vector<std::string> names;
  for (int j = 0; j < scenario.object_count(); ++j) {
    names.push_back(j == scenario.destination_index()
                        ? std::string("destination")
                        : fmt::format("obstacle {}", j + 1));
  }
  return names;
}

TrackBank::TrackBank(const Config& config, std::vector<double> range_guesses,
                     std::vector<std::string> object_names, std::uint64_t seed,
                     std::uint64_t run, int extra_slots)
    : destination_(static_cast<int>(range_guesses.size()) - 1),
      range_guesses_(std::move(range_guesses)),
      names_(std::move(object_names)),
      dt_(config.sim.dt),
      prerun_steps_(std::llround(config.track.prerun_duration / config.sim.dt)),
      policy_(config.sim.on_track_failure),
      estimator_options_(config.estimator),
      track_options_(config.track),
      seed_(seed),
      run_(run) {
  for (int i = 0; i < extra_slots; ++i) {
    range_guesses_.push_back(range_guesses_.front());
    names_.push_back(fmt::format("track {}", destination_ + i + 1));
  }
  const int slots = static_cast<int>(range_guesses_.size());
  tracks_.reserve(range_guesses_.size());
  for (int j = 0; j < slots; ++j) {
    tracks_.push_back(MakeTrack(j));
    object_of_.push_back(j < destination_ + 1 ? j : -1);
  }
  frozen_.assign(range_guesses_.size(), 0);
  updated_.assign(range_guesses_.size(), 0);
  finished_prerun_.assign(range_guesses_.size(), 0);
}

Track TrackBank::MakeTrack(int j) const {
  const bool destination = j == destination_;
  // Each track's copy of the options carries the key of its own random
  // stream: (seed, run, slot).
  EstimatorOptions options = estimator_options_;
  options.random_key = {seed_, run_, static_cast<std::uint64_t>(j)};
  std::unique_ptr<Estimator> estimator = MakeEstimator(
      destination ? options.destination : options.obstacles, options);
  if (const EstimatorWrapper& wrap = EstimatorWrapperForTesting(); wrap) {
    estimator = wrap(std::move(estimator), run_, j);
  }
  return Track(std::move(estimator), track_options_);
}

void TrackBank::Reset(int j, double range_guess, int object) {
  tracks_[Index(j)] = MakeTrack(j);
  range_guesses_[Index(j)] = range_guess;
  object_of_[Index(j)] = object;
  frozen_[Index(j)] = 0;
  updated_[Index(j)] = 0;
  finished_prerun_[Index(j)] = 0;
}

int TrackBank::slot_of(int object) const {
  for (int j = 0; j < size(); ++j) {
    if (object_of_[Index(j)] == object) return j;
  }
  return -1;
}

Status TrackBank::Fail(long long k, int j, const Status& status) {
  std::string reason = fmt::format("{} at t={:.2f}s: {}", names_[Index(j)],
                                   k * dt_, status.reason());
  if (policy_ == TrackFailurePolicy::kFailRun) {
    return Status::Error(status.code(), std::move(reason));
  }
  frozen_[Index(j)] = 1;
  if (failures_++ == 0) first_failure_ = std::move(reason);
  return Status::Ok();
}

Status TrackBank::Step(long long k, const UavState& uav,
                       std::span<const std::optional<Sighting>> sightings) {
  std::fill(updated_.begin(), updated_.end(), 0);
  std::fill(finished_prerun_.begin(), finished_prerun_.end(), 0);
  if (stopped_) return Status::Ok();
  const int objects = size();
  // Measurement update (Steps 4.5-4.7), or Steps 1-2 at a first sighting.
  for (int j = 0; j < objects && j < static_cast<int>(sightings.size()); ++j) {
    const auto& sighting = sightings[Index(j)];
    if (!sighting || frozen_[Index(j)]) continue;
    Track& track = tracks_[Index(j)];
    Status s;
    if (track.initialized()) {
      s = track.Update(uav, sighting->bearing);
      updated_[Index(j)] = track.last_bearing_used();
    } else {
      s = track.Initialize(uav, sighting->bearing, range_guesses_[Index(j)],
                           k < prerun_steps_);
    }
    // An estimator that reports success but holds NaN is caught here,
    // before its estimate reaches guidance.
    if (s.ok() && !track.Current(uav).allFinite()) {
      s = Status::Error(
          FailureCode::kNonFinite,
          fmt::format("{}: estimate is not finite", track.estimator().name()));
    }
    if (!s.ok()) {
      updated_[Index(j)] = 0;
      if (Status f = Fail(k, j, s); !f.ok()) return f;
    }
  }
  // Pre-run bookkeeping (Steps 4-6) and the smoothing window (Step 7.2).
  for (int j = 0; j < objects; ++j) {
    Track& track = tracks_[Index(j)];
    if (!track.initialized() || k == 0 || frozen_[Index(j)]) continue;
    track.Record(uav);
    if (k == prerun_steps_) {
      if (Status s = track.FinishPrerun(uav); !s.ok()) {
        if (Status f = Fail(k, j, s); !f.ok()) return f;
        continue;
      }
      finished_prerun_[Index(j)] = 1;
      track.Record(uav);
    }
  }
  return Status::Ok();
}

Status TrackBank::Predict(long long k, const UavMotion& motion) {
  if (stopped_) return Status::Ok();
  for (int j = 0; j < size(); ++j) {
    Track& track = tracks_[Index(j)];
    if (!track.initialized() || frozen_[Index(j)]) continue;
    if (Status s = track.Predict(motion); !s.ok()) {
      if (Status f = Fail(k, j, s); !f.ok()) return f;
    }
  }
  return Status::Ok();
}

}  // namespace avoidlab
