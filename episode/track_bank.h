#pragma once

// The tracks of one episode, one per object (obstacles first, then the
// destination), and their life cycle: first sighting (Steps 1-2), pre-run
// and re-initialisation (Steps 4-6), measurement and time updates, the
// smoothing window (Step 7.2), and what a numerical failure does
// (sim.on_track_failure: fail the run, or freeze the track).

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/measurement_source.h"
#include "avoidlab/estimators/track.h"
#include "avoidlab/plant/scenario.h"

namespace avoidlab {

// The labels of a scenario's objects in failure messages: "obstacle 1",
// ..., "destination".
std::vector<std::string> ObjectNames(const Scenario& scenario);

class TrackBank {
 public:
  // `range_guesses`: the prior range of each object at its first sighting
  // (eq 18); `object_names` label failures ("obstacle 1", "destination").
  // `seed` and `run` key each track's own random stream (with the object's
  // index, EstimatorRandomKey); `run` also goes to the test seam
  // (episode/estimator_fault_seam.h).
  // `extra_slots` obstacle slots follow the destination's (data
  // association's room for false tracks; they start free).
  TrackBank(const Config& config, std::vector<double> range_guesses,
            std::vector<std::string> object_names, std::uint64_t seed,
            std::uint64_t run, int extra_slots = 0);

  // Step k at UAV state `uav`: the measurement update with this step's
  // bearings (Steps 4.5-4.7; a first bearing initialises the track), then
  // the pre-run bookkeeping and the smoothing window (Steps 4-6, 7.2).
  // Returns the failure when a track fails and the policy is fail_run (the
  // run must stop); under freeze_track the track freezes and Step goes on.
  Status Step(long long k, const UavState& uav,
              std::span<const std::optional<Sighting>> sightings);
  // Time update of every live track over [t, t + dt] (Steps 4.1-4.2), with
  // the same failure policy; `k` stamps a failure.
  Status Predict(long long k, const UavMotion& motion);

  // Data association (association.method = gnn, pda or jpda) reuses the
  // obstacle slots: Reset(j) puts slot j back to a new, uninitialised
  // track (a deleted track) that its next sighting initialises with range
  // guess `range_guess`; `object` is the object the slot follows from
  // then on, for the metrics only (-1: a false alarm's track, or none).
  void Reset(int j, double range_guess, int object);
  // The object slot j follows (j itself without data association; -1:
  // none, or a track started by a false alarm), and the slot that follows
  // object i (-1: none).
  int object_of(int j) const { return object_of_[Index(j)]; }
  int slot_of(int object) const;
  std::span<const int> objects_of_slots() const { return object_of_; }

  // Estimation is over (arrival): Step and Predict do nothing any more.
  void Stop() { stopped_ = true; }
  bool stopped() const { return stopped_; }

  int size() const { return static_cast<int>(tracks_.size()); }
  const std::vector<Track>& tracks() const { return tracks_; }
  const Track& track(int j) const { return tracks_[Index(j)]; }
  bool frozen(int j) const { return frozen_[Index(j)] != 0; }
  // At the last Step: whether track j's estimator took a bearing, and
  // whether its pre-run ended (re-initialised) successfully.
  bool updated(int j) const { return updated_[Index(j)] != 0; }
  bool finished_prerun(int j) const { return finished_prerun_[Index(j)] != 0; }
  std::span<const char> updated_flags() const { return updated_; }
  std::span<const char> frozen_flags() const { return frozen_; }

  // freeze_track: how many tracks froze, and the first one's reason.
  int failures() const { return failures_; }
  const std::string& first_failure_reason() const { return first_failure_; }

 private:
  static std::size_t Index(int j) { return static_cast<std::size_t>(j); }
  // Returns the run-ending status under fail_run, Ok after freezing.
  Status Fail(long long k, int j, const Status& status);

  Track MakeTrack(int j) const;

  std::vector<Track> tracks_;
  int destination_;  // the destination's slot
  std::vector<int> object_of_;
  std::vector<double> range_guesses_;
  std::vector<std::string> names_;
  double dt_;
  long long prerun_steps_;
  TrackFailurePolicy policy_;
  EstimatorOptions estimator_options_;
  TrackOptions track_options_;
  std::uint64_t seed_, run_;
  std::vector<char> frozen_, updated_, finished_prerun_;
  bool stopped_ = false;
  int failures_ = 0;
  std::string first_failure_;
};

}  // namespace avoidlab
