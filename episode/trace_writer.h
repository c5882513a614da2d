#pragma once

// Per-step trace of one episode as CSV (`avoidlab run`): the true and
// estimated positions of every object, the native covariance diagonal, the
// command and the aiming decision. A value that does not exist (no estimate
// yet, no decision in the pre-run, no collision cone, no truth of an object
// in a replayed log) is an empty cell.

#include <string>

#include "avoidlab/episode/episode_step.h"

namespace avoidlab {

class TraceWriter final : public EpisodeObserver {
 public:
  void OnStart(const Scenario& scenario) override;  // the header
  void OnStep(const EpisodeStep& step) override;
  const std::string& csv() const { return csv_; }

 private:
  std::string csv_;
};

}  // namespace avoidlab
