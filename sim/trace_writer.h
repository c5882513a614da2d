#pragma once

// Per-step trace of one episode as CSV (`avoidlab run`): the true and
// estimated positions of every object, the native covariance diagonal, the
// command and the aiming decision.

#include <string>

#include "sim/episode.h"

namespace avoidlab {

class TraceWriter final : public EpisodeObserver {
 public:
  void OnStep(const EpisodeStep& step) override;
  const std::string& csv() const { return csv_; }

 private:
  std::string csv_;
};

}  // namespace avoidlab
