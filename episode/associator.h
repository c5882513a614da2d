#pragma once

// Data association between the camera and the obstacle tracks
// (association.method = gnn, pda or jpda; docs/world.md, False alarms and
// data association). The camera's slots arrive with their labels; the
// associator sees only the bearings. Each frame it gates every detection
// on each confirmed track's predicted bearing, gives each track its
// detection (gnn: an optimal assignment of the normalised innovations
// squared; pda: the probability-weighted combined bearing of its gate;
// jpda: the same with the weights taken jointly), coasts a track
// without one and deletes it after association.delete_after_misses frames,
// and starts tentative tracks from the detections no track took, confirmed
// after M of N frames into a free obstacle slot of the bank. The labels
// are read only to score it (AssociationOutcome) and to name the object a
// slot follows for the track metrics. The destination keeps its own,
// labelled bearing.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "avoidlab/association/association_options.h"
#include "avoidlab/config/config.h"
#include "avoidlab/episode/measurement_source.h"
#include "avoidlab/episode/track_bank.h"
#include "avoidlab/plant/camera.h"
#include "avoidlab/plant/scenario.h"
#include "avoidlab/record/run_record.h"

namespace avoidlab {

// Obstacle track slots beyond the scenario's obstacles (association.
// extra_tracks with data association, else none).
int ExtraTrackSlots(const Config& config);

class Associator {
 public:
  // The bank's obstacle slots start free: tracks begin at confirmation.
  Associator(const Config& config, const Scenario& scenario, TrackBank& bank);

  // At a measurement instant k, from the UAV as believed: `detections` are
  // the source's slots (the objects', then false alarms); `assigned` gets
  // one sighting per bank slot, the destination's passed through. Starts
  // (Reset) and deletes bank slots.
  void Assign(long long k, double t, const UavState& believed, TrackBank& bank,
              std::span<const std::optional<Sighting>> detections,
              std::span<std::optional<Sighting>> assigned);
  // After the bank's step: the OSPA distance between the confirmed
  // obstacle tracks and the true obstacles.
  void Score(const Scenario& truth, const TrackBank& bank,
             const UavState& believed);
  // The run's association measures.
  AssociationOutcome Outcome() const;

 private:
  struct Detection {
    Bearing bearing;
    int label = -1;  // the object; -1 a false alarm (scoring only)
    bool used = false;
  };
  struct Candidate {
    Bearing bearing;  // its latest detection
    // The majority label of its detections (Boyer-Moore vote: `label`
    // and its lead `votes`).
    int label = -1;
    int votes = 1;
    int hits = 1;
    int frames = 1;
  };
  void AssignGnn(const TrackBank& bank, std::span<std::optional<Sighting>> out);
  void AssignPda(const TrackBank& bank, std::span<std::optional<Sighting>> out);
  void Initiate(double t, TrackBank& bank,
                std::span<std::optional<Sighting>> assigned);
  double RangeGuess(int label) const;

  AssociationOptions options_;
  Camera camera_;
  double gate_;             // NIS threshold, -2 ln(1 - P_G)
  double clutter_density_;  // false alarms per rad^2 of the view
  int obstacles_;
  std::vector<double> range_guesses_;  // per object (scenario, eq 18)
  std::vector<int> obstacle_slots_;    // the bank's slots but the destination
  // Per bank slot (the destination's unused).
  struct Slot {
    Eigen::Vector2d predicted = Eigen::Vector2d::Zero();
    Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
    bool live = false;  // a confirmed, initialised, unfrozen track
    int misses = 0;
    int last_label = -2;  // the last real object it took, -2 none
  };
  std::vector<Slot> slots_;
  std::vector<Detection> detections_;
  std::vector<Candidate> candidates_;
  std::vector<int> live_;  // slots of the live tracks, this frame
  // PDA's gate members of one track, and OSPA's two sets (kept to spare
  // the allocations).
  long long jpda_fallbacks_ = 0;  // frames JPDA left to PDA (too many events)
  std::vector<double> nis_;
  std::vector<Eigen::Vector2d> innovations_;
  std::vector<std::size_t> members_;
  std::vector<Eigen::Vector3d> track_points_, object_points_;
  std::vector<char> ever_tracked_;
  UavState uav_;
  // Tallies.
  long long frames_ = 0, false_alarms_ = 0;
  long long real_assignments_ = 0, correct_assignments_ = 0;
  long long false_tracks_ = 0, deleted_tracks_ = 0, swaps_ = 0;
  double first_track_time_;
  double ospa_sum_ = 0.0;
  long long ospa_count_ = 0;
};

}  // namespace avoidlab
