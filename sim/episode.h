#pragma once

// One closed-loop episode (DESIGN data flow): scenario -> plant -> camera ->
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
#include "record/run_record.h"
#include "sim/config.h"
#include "sim/measurement_source.h"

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

}  // namespace avoidlab
