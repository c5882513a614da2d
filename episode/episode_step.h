#pragma once

// The step view of an episode: what an observer (the trace, the track
// metrics, a bearing-log recorder) sees at every step of a closed-loop
// episode or a replay, and the observer interface. The metrics depend on
// this view, not on the driver.

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include "avoidlab/episode/measurement_source.h"
#include "avoidlab/estimators/track.h"
#include "avoidlab/guidance/guidance.h"
#include "avoidlab/plant/scenario.h"
#include "avoidlab/record/run_record.h"

namespace avoidlab {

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
  // Per track slot: the object it follows (-1: none, or a false alarm's
  // track). Empty: slot j is object j's, as without data association.
  std::span<const int> object_of_slot;
  // This step's bearings, one slot per object (empty span: no measurement
  // instant, or tracking has stopped).
  std::span<const std::optional<Sighting>> sightings;
  bool tracking = false;  // the tracks still run (not arrived, not truth)
  const std::vector<ObstacleBelief>* obstacle_beliefs = nullptr;
  Eigen::Vector3d destination_belief = Eigen::Vector3d::Zero();
  const GuidanceDecision* decision = nullptr;  // null during the pre-run
};

// The track slot that follows object j at this step: j itself without
// data association; -1 when no track follows it.
inline int SlotOfObject(const EpisodeStep& step, int j) {
  if (step.object_of_slot.empty()) return j;
  for (std::size_t s = 0; s < step.object_of_slot.size(); ++s) {
    if (step.object_of_slot[s] == j) return static_cast<int>(s);
  }
  return -1;
}

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  // Before the first step (also when the run fails before it).
  virtual void OnStart(const Scenario& /*scenario*/) {}
  virtual void OnStep(const EpisodeStep& step) = 0;
  // After the last step, with the run's result.
  virtual void OnEnd(const EpisodeResult& /*result*/) {}
};

}  // namespace avoidlab
