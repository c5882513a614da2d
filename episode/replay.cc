#include "avoidlab/episode/replay.h"

#include <fmt/format.h>

#include <cmath>

#include "avoidlab/episode/encounter_outcome.h"
#include "avoidlab/episode/flight.h"
#include "avoidlab/episode/logged_measurements.h"
#include "avoidlab/episode/track_bank.h"

namespace avoidlab {
namespace {

// The acceleration over the interval that starts at log step i: the logged
// one, or else the velocity change to the next logged step over its time
// (zero after the last step).
Eigen::Vector3d StepAcceleration(const BearingLog& log, std::size_t i,
                                 double dt) {
  const LoggedStep& step = log.steps[i];
  if (step.acceleration) return *step.acceleration;
  if (i + 1 >= log.steps.size()) return Eigen::Vector3d::Zero();
  const LoggedStep& next = log.steps[i + 1];
  return (next.uav.velocity - step.uav.velocity) /
         (static_cast<double>(next.k - step.k) * dt);
}

}  // namespace

Scenario ReplayScenario(const Config& config, const BearingLog& log) {
  const Eigen::Vector3d unknown =
      Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Scenario scenario;
  scenario.uav = log.steps.front().uav;
  for (int i = 0; i < log.obstacles; ++i) {
    const auto& truth = log.truth[static_cast<std::size_t>(i)];
    scenario.obstacles.push_back(
        {truth ? *truth : unknown, config.scenario.safety_radius});
  }
  const auto& destination = log.truth.back();
  scenario.destination = destination ? *destination : unknown;
  scenario.range_guesses = log.range_guesses;
  return scenario;
}

namespace {

// The log flies the UAV: a logged step brings its state and motion;
// between logged steps the UAV flies on with the last acceleration. No
// guidance.
class ReplayPilot final : public Pilot {
 public:
  ReplayPilot(const BearingLog& log, const Scenario& scenario, double dt)
      : log_(log), scenario_(scenario), dt_(dt) {}

  void BeginStep(long long k, double, UavState& uav, TrackBank&,
                 EpisodeResult&) override {
    if (next_logged_ < log_.steps.size() && log_.steps[next_logged_].k == k) {
      uav = log_.steps[next_logged_].uav;
      acceleration_ = StepAcceleration(log_, next_logged_, dt_);
      ++next_logged_;
    }
  }

  Eigen::Vector3d Command(long long, bool, const UavState&, const UavState&,
                          const TrackBank&, EpisodeStep& step,
                          EpisodeResult&) override {
    step.obstacle_beliefs = &no_beliefs_;
    step.destination_belief = scenario_.destination;
    return acceleration_;
  }

  bool Done(long long k, bool, const UavState&, EpisodeResult&) override {
    return k == log_.steps.back().k;
  }

  UavState Next(long long k, const UavState& uav,
                const Eigen::Vector3d& acceleration) override {
    const bool next_is_logged = log_.steps[next_logged_].k == k + 1;
    return next_is_logged ? log_.steps[next_logged_].uav
                          : PropagateUav(uav, acceleration, dt_);
  }
  std::string_view OverflowCause() const override {
    return "propagated over a gap";
  }

 private:
  const BearingLog& log_;
  const Scenario& scenario_;
  double dt_;
  std::size_t next_logged_ = 0;  // the first log step not yet reached
  Eigen::Vector3d acceleration_ = Eigen::Vector3d::Zero();
  const std::vector<ObstacleBelief> no_beliefs_;
};

}  // namespace

EpisodeResult ReplayLog(const Config& config, const BearingLog& log,
                        EpisodeObserver* observer) {
  Scenario scenario = ReplayScenario(config, log);
  const LoggedMeasurements source(log);
  // A replay is run 0 of the config's seed: a randomised estimator draws
  // the same numbers each time the log is replayed.
  TrackBank bank(config, scenario.range_guesses, ObjectNames(scenario),
                 static_cast<std::uint64_t>(config.monte_carlo.seed), 0);
  EpisodeResult result;
  StartOutcome(scenario, scenario.uav, result);
  for (int i = 0; i < log.obstacles; ++i) {
    if (!log.truth[static_cast<std::size_t>(i)]) {
      result.obstacles[i].time_of_closest_approach = std::nan("");
    }
  }
  if (observer) observer->OnStart(scenario);
  ReplayPilot pilot(log, scenario, config.sim.dt);
  FlySteps(config, scenario, log.steps.front().k, scenario.uav, source, pilot,
           bank, observer, result);
  return result;
}

void DropMetricsWithoutTruth(const BearingLog& log, EpisodeResult& result) {
  for (int j = 0; j < log.object_count(); ++j) {
    const auto ju = static_cast<std::size_t>(j);
    if (!log.truth[ju] && ju < result.tracks.size()) {
      result.tracks[ju].metrics = TrackMetrics{};
    }
  }
}

}  // namespace avoidlab
