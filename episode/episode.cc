#include "avoidlab/episode/episode.h"

#include <fmt/format.h>

#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "avoidlab/episode/delayed_measurements.h"
#include "avoidlab/episode/encounter_outcome.h"
#include "avoidlab/episode/flight.h"
#include "avoidlab/episode/geometry.h"
#include "avoidlab/episode/scripted_pilot.h"
#include "avoidlab/episode/simulated_camera.h"
#include "avoidlab/episode/track_bank.h"
#include "avoidlab/episode/turned_measurements.h"
#include "avoidlab/guidance/prerun_weave.h"
#include "avoidlab/plant/random_streams.h"

namespace avoidlab {
namespace {

// What guidance steers on at this step: the smoothed track estimates with
// their estimators' velocities (zero for a still-object state) and, for
// uncertainty-aware guidance (`covariances`), their covariances; or the
// truth (sim.belief = truth, truth_with_tracks), which has none. Returns
// the number of obstacle beliefs filled in (belief j is obstacle
// obstacle_of[j]) and sets `destination`; false when guidance has nothing
// to steer on yet (the destination is not tracked).
bool GuidanceBeliefs(const Scenario& scenario, const TrackBank& bank,
                     BeliefSource source, bool covariances, const UavState& uav,
                     std::vector<ObstacleBelief>& beliefs,
                     std::vector<int>& obstacle_of, int& count,
                     Eigen::Vector3d& destination) {
  const bool truth = source != BeliefSource::kEstimated;
  count = 0;
  const int d = scenario.destination_index();
  const int obstacles = static_cast<int>(scenario.obstacles.size());
  // The truth's obstacles, or the bank's obstacle slots: slot j follows
  // object bank.object_of(j), j itself without data association (with it,
  // the slots after the destination's are obstacle slots too).
  const int slots = truth ? obstacles : bank.size();
  for (int j = 0; j < slots; ++j) {
    if (j == d || (!truth && !bank.track(j).initialized())) continue;
    obstacle_of[static_cast<std::size_t>(count)] =
        truth ? j : bank.object_of(j);
    ObstacleBelief& b = beliefs[static_cast<std::size_t>(count++)];
    b.position =
        truth ? scenario.obstacles[j].position : bank.track(j).Smoothed();
    // The protected radius is the obstacles' (the same for every obstacle
    // of a family): a slot past them takes the last one's.
    b.safety_radius =
        scenario.obstacles[static_cast<std::size_t>(std::min(j, obstacles - 1))]
            .safety_radius;
    b.velocity = truth ? scenario.obstacles[j].velocity
                       : bank.track(j).estimator().InertialVelocity(uav);
    if (covariances && !truth) {
      const Eigen::Matrix<double, 6, 6> P =
          bank.track(j).estimator().InertialStateCovariance(uav);
      b.position_covariance = P.topLeftCorner<3, 3>();
      b.velocity_covariance = P.bottomRightCorner<3, 3>();
    }
  }
  destination = truth ? scenario.destination : bank.track(d).Smoothed();
  return truth || bank.track(d).initialized();
}

// Guidance and the plant: the collision-cone guidance after the pre-run
// (Steps 7.3-7.6, straight flight before), the UAV kinematics with the
// truth process noise (Step 7.7), arrival and the end tests.
class ClosedLoopPilot final : public Pilot {
 public:
  ClosedLoopPilot(const Config& config, const Scenario& scenario,
                  const RandomStreams& streams)
      : config_(config),
        scenario_(scenario),
        streams_(streams),
        guidance_(config.guidance),
        beliefs_(scenario.obstacles.size() + ExtraTrackSlots(config)),
        obstacle_of_(beliefs_.size()),
        max_steps_(std::llround(config.sim.time_limit / config.sim.dt)),
        process_sigma_(config.process_noise.StepSigma(config.sim.dt)) {
    guidance_.Reset(scenario.destination_index());
  }

  // Arrival: estimation and guidance are over; coast until passing.
  void BeginStep(long long, double t, UavState& uav, TrackBank& bank,
                 EpisodeResult& result) override {
    if (!arrived_ && (scenario_.destination - uav.position).norm() <
                         config_.sim.arrival_radius) {
      arrived_ = true;
      bank.Stop();
      result.arrival_time = t;
    }
  }

  Eigen::Vector3d Command(long long k, bool closed_loop, const UavState& uav,
                          const UavState& believed, const TrackBank& bank,
                          EpisodeStep& step, EpisodeResult& result) override {
    // Guidance on the estimates steers from the UAV's believed state;
    // the perfect-information reference from the truth.
    const UavState& own =
        config_.sim.belief == BeliefSource::kEstimated ? believed : uav;
    Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
    decision_ = GuidanceDecision{};
    Eigen::Vector3d destination_belief = scenario_.destination;
    const bool guided = closed_loop && !arrived_;
    if (guided) {
      int count = 0;
      if (GuidanceBeliefs(scenario_, bank, config_.sim.belief,
                          uncertainty_aware_, own, beliefs_, obstacle_of_,
                          count, destination_belief)) {
        decision_ = guidance_.Step(
            own, std::span<const ObstacleBelief>(beliefs_.data(), count),
            destination_belief);
        if (decision_.critical_obstacle >= 0) {
          RecordCommit(static_cast<double>(k) * config_.sim.dt, uav, own,
                       result);
        }
        acceleration = LimitAcceleration(decision_.acceleration,
                                         config_.uav.acceleration_limit);
        if (decision_.saturated) ++result.saturated_steps;
      }
    }
    // The pre-run's observability weave, when declared.
    if (!closed_loop && !arrived_ &&
        config_.guidance.prerun_weave_acceleration > 0.0) {
      acceleration = LimitAcceleration(
          PrerunWeaveAcceleration(config_.guidance.prerun_weave_acceleration,
                                  config_.guidance.prerun_weave_period,
                                  static_cast<double>(k) * config_.sim.dt),
          config_.uav.acceleration_limit);
    }
    step.obstacle_beliefs = &beliefs_;
    step.destination_belief = destination_belief;
    step.decision = guided ? &decision_ : nullptr;
    return acceleration;
  }

  // The first step guidance avoids an obstacle: the closest point of
  // approach its belief predicts (from the UAV's state guidance steers
  // from, `own`, with the velocity it steers on) against the truth's.
  void RecordCommit(double t, const UavState& uav, const UavState& own,
                    EpisodeResult& result) {
    const auto j = static_cast<std::size_t>(decision_.critical_obstacle);
    const int i = obstacle_of_[j];
    if (i < 0) return;  // a false alarm's track
    ObstacleOutcome& o = result.obstacles[static_cast<std::size_t>(i)];
    if (!std::isnan(o.commit_time)) return;
    const ObstacleBelief& belief = beliefs_[j];
    const Obstacle& truth = scenario_.obstacles[static_cast<std::size_t>(i)];
    // The velocity guidance steers on: none when it reads objects as still.
    const Eigen::Vector3d believed_velocity = config_.guidance.relative_velocity
                                                  ? belief.velocity
                                                  : Eigen::Vector3d::Zero();
    const CpaPrediction believed = PredictCpa(belief.position - own.position,
                                              believed_velocity - own.velocity);
    const CpaPrediction actual = PredictCpa(truth.position - uav.position,
                                            truth.velocity - uav.velocity);
    o.commit_time = t;
    o.commit_cpa_miss_error = believed.miss - actual.miss;
    o.commit_cpa_time_error = believed.time - actual.time;
  }

  // Termination: the destination is passed (closing speed <= 0), or the
  // time limit.
  bool Done(long long k, bool closed_loop, const UavState& uav,
            EpisodeResult& result) override {
    if (closed_loop &&
        (scenario_.destination - uav.position).dot(uav.velocity) <= 0.0) {
      return true;
    }
    if (k >= max_steps_) {
      result.status = RunStatus::kTimeout;
      result.reason = fmt::format("destination not passed after {}s",
                                  config_.sim.time_limit);
      return true;
    }
    return false;
  }

  UavState Next(long long k, const UavState& uav,
                const Eigen::Vector3d& acceleration) override {
    UavState next = PropagateUav(uav, acceleration, config_.sim.dt);
    next.position += process_sigma_.cwiseProduct(
        streams_.Normal3(Stream::kProcessNoise, 0, k));
    return next;
  }
  // Extreme but legal speeds or gains can overflow the kinematics.
  std::string_view OverflowCause() const override {
    return "speed or acceleration overflow";
  }

 private:
  const Config& config_;
  const Scenario& scenario_;
  const RandomStreams& streams_;
  Guidance guidance_;
  std::vector<ObstacleBelief> beliefs_;
  std::vector<int> obstacle_of_;  // belief j is obstacle obstacle_of_[j]
  GuidanceDecision decision_;
  long long max_steps_;
  Eigen::Vector3d process_sigma_;
  bool uncertainty_aware_ =
      config_.guidance.z_position > 0.0 || config_.guidance.z_velocity > 0.0;
  bool arrived_ = false;
};

}  // namespace

EpisodeResult RunEpisode(const Config& config, std::uint64_t seed,
                         std::uint64_t run, EpisodeObserver* observer) {
  const RandomStreams streams(seed, run);
  // The world's truth: its obstacles move over the episode (MovingObjects).
  Scenario scenario = DrawScenario(config.scenario, streams);
  const SimulatedCamera camera(scenario, config.camera, streams,
                               config.CameraPeriodSteps());
  // The UAV's navigation error turns each bearing as it is taken; a
  // camera with latency then delivers it late.
  std::optional<NavigationError> navigation;
  std::optional<TurnedMeasurements> turned;
  if (config.navigation.enabled()) {
    navigation.emplace(config.navigation, streams, config.sim.dt);
    turned.emplace(camera, *navigation);
  }
  const MeasurementSource& taken =
      turned ? static_cast<const MeasurementSource&>(*turned) : camera;
  const int latency = config.CameraLatencySteps();
  std::optional<DelayedMeasurements> delayed;
  if (latency > 0) {
    delayed.emplace(
        taken, latency,
        scenario.object_count() + Camera(config.camera).ClutterCapacity());
  }
  const MeasurementSource& source =
      delayed ? static_cast<const MeasurementSource&>(*delayed) : taken;
  TrackBank bank(config, scenario.range_guesses, ObjectNames(scenario), seed,
                 run, ExtraTrackSlots(config));
  // With the truth belief source guidance is tested alone: no tracks run.
  if (config.sim.belief == BeliefSource::kTruth) bank.Stop();

  EpisodeResult result;
  result.run = run;
  StartOutcome(scenario, scenario.uav, result);
  if (observer) observer->OnStart(scenario);
  const UavState& uav = scenario.uav;
  for (int j = 0; j < scenario.object_count(); ++j) {
    if (!scenario.ObjectPosition(j).allFinite() || !uav.position.allFinite() ||
        !uav.velocity.allFinite()) {
      MarkFailed(result,
                 Status::Error(FailureCode::kNonFinite,
                               "the drawn scenario is not finite (extreme "
                               "scenario ranges)"));
      result.final_time = 0.0;
      if (observer) observer->OnEnd(result);
      return result;
    }
  }
  MovingObjects motion(config.scenario.motion_model(), streams, config.sim.dt,
                       static_cast<int>(scenario.obstacles.size()));
  const UavState start = scenario.uav;
  NavigationError* const navigation_error = navigation ? &*navigation : nullptr;
  // Data association: the tracks start from the detections.
  std::optional<Associator> associator;
  if (config.association.enabled() &&
      config.sim.belief != BeliefSource::kTruth) {
    associator.emplace(config, scenario, bank);
  }
  Associator* const association = associator ? &*associator : nullptr;
  if (config.scenario.family == EncounterFamily::kScripted) {
    ScriptedPilot pilot(config, scenario, streams);
    FlySteps(config, scenario, 0, start, source, pilot, bank, observer, result,
             &motion, navigation_error, association);
  } else {
    ClosedLoopPilot pilot(config, scenario, streams);
    FlySteps(config, scenario, 0, start, source, pilot, bank, observer, result,
             &motion, navigation_error, association);
  }
  if (config.association.enabled()) {
    result.has_association = true;
    if (associator) result.association = associator->Outcome();
  }
  return result;
}

}  // namespace avoidlab
