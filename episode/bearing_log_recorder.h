#pragma once

// `avoidlab run --record-log FILE`: the simulated episode as a bearing log
// (episode/bearing_log.h, docs/replay.md), its declared table
// (BearingLogSchema) after a comment line. Every step where the tracks run
// gives one row per sighting, or one UAV-only row when nothing was seen;
// each row has the applied acceleration, the object's range guess, sigma
// and the truth. Numbers are shortest round-trip, so a replay reads back
// the very bits the episode used.

#include <string>

#include "avoidlab/episode/episode_step.h"
#include "avoidlab/record/table.h"

namespace avoidlab {

class BearingLogRecorder final : public EpisodeObserver {
 public:
  // `dt`: sim.dt, stated in the log's comment line.
  explicit BearingLogRecorder(double dt) : dt_(dt) {}

  void OnStart(const Scenario& scenario) override;  // the comment line
  void OnStep(const EpisodeStep& step) override;
  std::string csv() const { return comment_ + TableCsv(table_); }

 private:
  void Vector(const Eigen::Vector3d& v);
  double dt_;
  std::string comment_;
  Table table_{TableSchema{}};
};

}  // namespace avoidlab
