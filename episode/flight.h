#pragma once

// The one driver of an episode's steps, for the closed loop and for the
// replay of a log alike: at every step k the measurement source's
// bearings, the track bank's step (Steps 4-7.2), the pilot's command,
// the observers' step view, the end test, the UAV's next state, the
// encounter's outcome and the tracks' time update (Steps 4.1-4.2). What
// differs is the pilot: guidance and the plant fly the closed loop; the
// log flies a replay.

#include <Eigen/Core>
#include <string_view>

#include "avoidlab/common/status.h"
#include "avoidlab/config/config.h"
#include "avoidlab/episode/associator.h"
#include "avoidlab/episode/episode_step.h"
#include "avoidlab/episode/measurement_source.h"
#include "avoidlab/episode/moving_objects.h"
#include "avoidlab/episode/track_bank.h"
#include "avoidlab/plant/navigation_error.h"
#include "avoidlab/plant/scenario.h"
#include "avoidlab/plant/uav.h"
#include "avoidlab/record/run_record.h"

namespace avoidlab {

class Pilot {
 public:
  virtual ~Pilot() = default;
  // Step k begins with the UAV at `uav` (a replay puts a logged state
  // there); the closed loop's arrival stops the bank here.
  virtual void BeginStep(long long k, double t, UavState& uav, TrackBank& bank,
                         EpisodeResult& result) = 0;
  // The acceleration over [t, t + dt], after the tracks' step, with the
  // guidance part of the step view (decision, beliefs) when there is one.
  // `uav` is the truth, `believed` the UAV's state as its navigation has
  // it (the truth without navigation error).
  virtual Eigen::Vector3d Command(long long k, bool closed_loop,
                                  const UavState& uav, const UavState& believed,
                                  const TrackBank& bank, EpisodeStep& step,
                                  EpisodeResult& result) = 0;
  // True when the episode ends after step k (the destination passed, the
  // time limit, the log's last step); a timeout sets its status here.
  virtual bool Done(long long k, bool closed_loop, const UavState& uav,
                    EpisodeResult& result) = 0;
  // The UAV's state at step k + 1. One that is not finite fails the run
  // with "UAV state not finite at t=...s (OverflowCause())".
  virtual UavState Next(long long k, const UavState& uav,
                        const Eigen::Vector3d& acceleration) = 0;
  virtual std::string_view OverflowCause() const = 0;
};

// Flies steps first_step, first_step + 1, ... from the UAV at `uav` until
// the pilot is done or a track or the pilot fails, then finishes the
// result (FinishRun). The caller has started the outcome (StartOutcome)
// and told the observer (OnStart). `world` is the truth the step reads;
// `motion` (null: the objects stand still) moves its obstacles after each
// step; `navigation` (null: none), advanced to each step before it is
// measured, gives the tracks and the pilot the UAV's state with its
// navigation error (the source turns the bearings, TurnedMeasurements);
// `associator` (null: each object's bearing to its own track) gives the
// bank's slots their detections.
void FlySteps(const Config& config, Scenario& world, long long first_step,
              UavState uav, const MeasurementSource& source, Pilot& pilot,
              TrackBank& bank, EpisodeObserver* observer, EpisodeResult& result,
              MovingObjects* motion = nullptr,
              NavigationError* navigation = nullptr,
              Associator* associator = nullptr);

}  // namespace avoidlab
