// The detect-and-avoid measures of a run on synthetic trajectories: the
// step geometry (horizontal separation, the NMAC cylinder) against
// hand-worked cases, and the outcome of straight flights past a still and
// a moving obstacle recorded step by step as the episode records them.

#include <gtest/gtest.h>

#include <cmath>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/encounter_outcome.h"
#include "avoidlab/episode/geometry.h"
#include "avoidlab/episode/track_bank.h"

namespace avoidlab {
namespace {

using Eigen::Vector3d;

TEST(StepGeometry, HorizontalSeparationIgnoresHeight) {
  // The object passes 10 m to the side and 50 m above.
  EXPECT_DOUBLE_EQ(
      HorizontalSegmentDistance(Vector3d(100, 10, 50), Vector3d(-100, 10, 50)),
      10.0);
  // A segment that stops short: its nearer end.
  EXPECT_DOUBLE_EQ(
      HorizontalSegmentDistance(Vector3d(300, 40, 0), Vector3d(200, 40, 9)),
      std::hypot(200.0, 40.0));
}

TEST(StepGeometry, CylinderEntryNeedsBothSeparationsSmallAtOnce) {
  const double h = 152.4, v = 30.5;
  // Head on, 100 m to the side and 20 m above: inside.
  EXPECT_TRUE(SegmentEntersCylinder(Vector3d(500, 100, 20),
                                    Vector3d(-500, 100, 20), h, v));
  // 160 m to the side, or 40 m above: outside.
  EXPECT_FALSE(SegmentEntersCylinder(Vector3d(500, 160, 0),
                                     Vector3d(-500, 160, 0), h, v));
  EXPECT_FALSE(
      SegmentEntersCylinder(Vector3d(500, 0, 40), Vector3d(-500, 0, 40), h, v));
  // The step ends before the object comes near.
  EXPECT_FALSE(
      SegmentEntersCylinder(Vector3d(500, 0, 0), Vector3d(400, 0, 0), h, v));
  // Straight down through the axis.
  EXPECT_TRUE(
      SegmentEntersCylinder(Vector3d(0, 0, 100), Vector3d(0, 0, -100), h, v));
  // Horizontally inside for s in (0.119, 0.881), vertically only for
  // s < 0.076: never both at once.
  EXPECT_FALSE(
      SegmentEntersCylinder(Vector3d(-200, 0, 0), Vector3d(200, 0, 400), h, v));
  // Grazing the side wall is not an entry (strict inequalities).
  EXPECT_FALSE(
      SegmentEntersCylinder(Vector3d(100, h, 0), Vector3d(-100, h, 0), h, v));
  // A segment that stays inside.
  EXPECT_TRUE(
      SegmentEntersCylinder(Vector3d(10, 0, 0), Vector3d(-10, 0, 0), h, v));
}

// A straight flight of the UAV along x at 10 m/s from the origin past
// obstacles, recorded step by step (dt = 0.5 s) the way FlySteps does.
struct StraightFlight {
  Config config;
  Scenario scenario;
  EpisodeResult result;

  explicit StraightFlight(const std::vector<Obstacle>& obstacles) {
    scenario.uav.position = Vector3d::Zero();
    scenario.uav.velocity = Vector3d(10, 0, 0);
    scenario.obstacles = obstacles;
    scenario.destination = Vector3d(600, 30, 0);
    scenario.range_guesses.assign(obstacles.size() + 1, 100.0);
  }

  void Fly(int steps) {
    TrackBank bank(config, scenario.range_guesses, ObjectNames(scenario), 1, 0);
    StartOutcome(scenario, scenario.uav, result);
    const double dt = 0.5;
    FlightTally tally = StartTally(config.scenario, dt, scenario.uav, 0.0);
    UavState uav = scenario.uav;
    for (int k = 0; k < steps; ++k) {
      std::vector<Vector3d> before;
      for (Obstacle& o : scenario.obstacles) {
        before.push_back(o.position);
        o.position += o.velocity * dt;
      }
      const Vector3d to = uav.position + uav.velocity * dt;
      RecordMove(scenario, before, bank, uav, to, k * dt, tally, result);
      uav.position = to;
    }
  }
};

TEST(EncounterMeasures, AStillObstacleTheUavPassesBeside) {
  // 8 m to the side and 6 m below the path at x = 200: D = 10 m,
  // horizontal separation 8 m; with d = 20 m the safety sphere is entered.
  StraightFlight flight({{Vector3d(200, 8, -6), 20.0, Vector3d::Zero()}});
  flight.Fly(80);
  const ObstacleOutcome& o = flight.result.obstacles[0];
  EXPECT_NEAR(o.closest_approach, 10.0, 1e-12);
  EXPECT_NEAR(o.min_horizontal_separation, 8.0, 1e-12);
  EXPECT_EQ(o.nmac, 1.0);
  // The same pass with the cylinder volume of 152.4 m / 30.5 m: inside.
  StraightFlight cylinder({{Vector3d(200, 8, -6), 20.0, Vector3d::Zero()}});
  cylinder.config.scenario.nmac = NmacVolume::kCylinder;
  cylinder.Fly(80);
  EXPECT_EQ(cylinder.result.obstacles[0].nmac, 1.0);
  // 35 m below: outside the cylinder though 8 m aside horizontally.
  StraightFlight below({{Vector3d(200, 8, -35), 20.0, Vector3d::Zero()}});
  below.config.scenario.nmac = NmacVolume::kCylinder;
  below.Fly(80);
  EXPECT_EQ(below.result.obstacles[0].nmac, 0.0);
  EXPECT_NEAR(below.result.obstacles[0].min_horizontal_separation, 8.0, 1e-12);
}

TEST(EncounterMeasures, AHeadOnIntruderBetweenTwoSamples) {
  // The intruder closes head on at 90 m/s relative, 25 m to the side. The
  // samples, every 45 m of relative motion, come no closer than 26.1 m
  // (7.5 m before it); the step's chord passes at 25 m: the measures are
  // those of the relative motion over the step, so a 26 m cylinder is
  // entered and a 24 m one is not.
  StraightFlight flight({{Vector3d(322.5, 25, 0), 20.0, Vector3d(-80, 0, 0)}});
  flight.config.scenario.nmac = NmacVolume::kCylinder;
  flight.config.scenario.nmac_horizontal = 26.0;
  flight.config.scenario.nmac_vertical = 5.0;
  flight.Fly(20);
  const ObstacleOutcome& o = flight.result.obstacles[0];
  EXPECT_NEAR(o.closest_approach, 25.0, 1e-9);
  EXPECT_NEAR(o.min_horizontal_separation, 25.0, 1e-9);
  EXPECT_EQ(o.nmac, 1.0);
  StraightFlight narrow({{Vector3d(322.5, 25, 0), 20.0, Vector3d(-80, 0, 0)}});
  narrow.config.scenario = flight.config.scenario;
  narrow.config.scenario.nmac_horizontal = 24.0;
  narrow.Fly(20);
  EXPECT_EQ(narrow.result.obstacles[0].nmac, 0.0);
}

TEST(EncounterMeasures, AStraightFlightCostsNothingAndADetourItsLength) {
  // Straight along x: no extra path, no extra time, wherever the
  // destination lies beside the path.
  StraightFlight straight({{Vector3d(200, 80, 0), 20.0, Vector3d::Zero()}});
  straight.Fly(130);
  EXPECT_NEAR(straight.result.destination_miss, 30.0, 1e-9);
  EXPECT_NEAR(straight.result.extra_path, 0.0, 1e-9);
  EXPECT_NEAR(straight.result.extra_time, 0.0, 1e-9);

  // A dogleg: 30 s at 10 m/s towards (3, 4)/5, then 30 s back along
  // (3, -4)/5, ending at the destination (360, 0): 600 m flown against a
  // straight line of 360 m, 24 s more than that line at 10 m/s.
  Config config;
  Scenario scenario;
  scenario.uav.velocity = Vector3d(6, 8, 0);
  scenario.destination = Vector3d(360, 0, 0);
  scenario.range_guesses = {100.0};
  TrackBank bank(config, scenario.range_guesses, ObjectNames(scenario), 1, 0);
  EpisodeResult result;
  StartOutcome(scenario, scenario.uav, result);
  const double dt = 0.5;
  FlightTally tally = StartTally(config.scenario, dt, scenario.uav, 0.0);
  UavState uav = scenario.uav;
  for (int k = 0; k < 130; ++k) {
    if (k == 60) uav.velocity = Vector3d(6, -8, 0);
    const Vector3d to = uav.position + uav.velocity * dt;
    RecordMove(scenario, {}, bank, uav, to, k * dt, tally, result);
    uav.position = to;
  }
  EXPECT_NEAR(result.destination_miss, 0.0, 1e-9);
  EXPECT_NEAR(result.extra_path, 240.0, 1e-9);
  EXPECT_NEAR(result.extra_time, 24.0, 1e-9);
}

TEST(EncounterMeasures, TheFirstAvoidanceIsTheEarliestCommit) {
  EpisodeResult r;
  r.obstacles.resize(3);
  EXPECT_TRUE(std::isnan(FirstAvoidanceTime(r)));
  r.obstacles[1].commit_time = 14.0;
  r.obstacles[2].commit_time = 12.5;
  EXPECT_EQ(FirstAvoidanceTime(r), 12.5);
  EXPECT_EQ(AnyNmac(r), 0.0);
  r.obstacles[2].nmac = 1.0;
  EXPECT_EQ(AnyNmac(r), 1.0);
}

}  // namespace
}  // namespace avoidlab
