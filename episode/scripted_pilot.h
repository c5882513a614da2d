#pragma once

// The pilot of the scripted family (plant/scripted_encounter.h): the
// ownship flies its heading schedule open loop -- no guidance, no arrival
// -- until scenario.scripted.duration (or sim.time_limit, a timeout),
// with the world's truth process noise on its position when that is on.

#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/flight.h"
#include "avoidlab/plant/random_streams.h"

namespace avoidlab {

class ScriptedPilot final : public Pilot {
 public:
  ScriptedPilot(const Config& config, const Scenario& world,
                const RandomStreams& streams);

  void BeginStep(long long, double, UavState&, TrackBank&,
                 EpisodeResult&) override {}
  Eigen::Vector3d Command(long long k, bool closed_loop, const UavState& uav,
                          const UavState& believed, const TrackBank& bank,
                          EpisodeStep& step, EpisodeResult& result) override;
  bool Done(long long k, bool closed_loop, const UavState& uav,
            EpisodeResult& result) override;
  UavState Next(long long k, const UavState& uav,
                const Eigen::Vector3d& acceleration) override;
  std::string_view OverflowCause() const override {
    return "scripted ownship overflow";
  }

 private:
  const Config& config_;
  const Scenario& world_;
  const RandomStreams& streams_;
  std::vector<ObstacleBelief> beliefs_;  // none: nothing steers
  long long last_step_;
  long long max_steps_;
  Eigen::Vector3d process_sigma_;
};

}  // namespace avoidlab
