#pragma once

// `avoidlab run --record-log FILE`: the simulated episode as a bearing log
// (episode/bearing_log.h, docs/replay.md). Every step where the tracks run
// gives one row per sighting, or one UAV-only row when nothing was seen;
// each row has the applied acceleration, the object's range guess, sigma
// and the truth. Numbers are shortest round-trip, so a replay reads back
// the very bits the episode used.

#include <string>

#include "avoidlab/episode/episode_step.h"

namespace avoidlab {

class BearingLogRecorder final : public EpisodeObserver {
 public:
  // `dt`: sim.dt, stated in the log's comment line.
  explicit BearingLogRecorder(double dt) : dt_(dt) {}

  void OnStart(const Scenario& scenario) override;  // comment and header
  void OnStep(const EpisodeStep& step) override;
  const std::string& csv() const { return csv_; }

 private:
  double dt_;
  std::string csv_;
};

}  // namespace avoidlab
