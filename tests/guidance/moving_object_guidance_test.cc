// Guidance against objects that move: the collision cone of the relative
// velocity, the priority by its time to the closest approach, the aim that
// leads the object (guidance/moving_object_aim.h), against hand-computed
// geometry; and still beliefs steered bit for bit as before.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <random>

#include "avoidlab/guidance/guidance.h"
#include "avoidlab/guidance/moving_object_aim.h"

namespace avoidlab {
namespace {

UavState AlongX(double u) {
  UavState uav;
  uav.velocity = {u, 0.0, 0.0};
  return uav;
}

ObstacleBelief Moving(const Eigen::Vector3d& position,
                      const Eigen::Vector3d& velocity) {
  return ObstacleBelief{position, 20.0, velocity};
}

const Eigen::Vector3d kDestination(600.0, 0.0, 0.0);

TEST(MovingObjectAim, LeadsTheTangentPointByTheObjectsMotion) {
  // Head-on at 10 m/s against a UAV at u = 10 m/s: the closing speed is
  // 20 m/s, the tangent point 100 m ahead is met after 5 s, when it has
  // come 50 m nearer: rho = (100, 10, 0) + 5 (-10, 0, 0) = (50, 10, 0).
  const Eigen::Vector3d tangent(100.0, 10.0, 0.0);
  const auto rho = MovingObjectAim(tangent, {-10.0, 0.0, 0.0}, 10.0);
  ASSERT_TRUE(rho.has_value());
  EXPECT_NEAR((*rho - Eigen::Vector3d(50.0, 10.0, 0.0)).norm(), 0.0, 1e-12);
  // The velocity it asks for, rho / tau = (10, 2, 0), keeps u and puts the
  // relative velocity (20, 2, 0) on the tangent.
  const Eigen::Vector3d wanted = *rho / 5.0;
  EXPECT_NEAR(wanted.x(), 10.0, 1e-12);
  EXPECT_NEAR((wanted - Eigen::Vector3d(-10.0, 0.0, 0.0)).cross(tangent).norm(),
              0.0, 1e-9);
}

TEST(MovingObjectAim, AStillObjectKeepsThePapersAim) {
  const Eigen::Vector3d tangent(180.0, -19.5, 3.0);
  const auto rho = MovingObjectAim(tangent, Eigen::Vector3d::Zero(), 12.0);
  ASSERT_TRUE(rho.has_value());
  EXPECT_EQ(*rho, tangent);
}

TEST(MovingObjectAim, NoAimWhenTheObjectCannotBeMetAhead) {
  // An object that draws away faster than u, or a tangent behind the UAV.
  EXPECT_FALSE(
      MovingObjectAim({100.0, 10.0, 0.0}, {12.0, 0.0, 0.0}, 10.0).has_value());
  EXPECT_FALSE(
      MovingObjectAim({100.0, 10.0, 0.0}, {10.0, 3.0, 0.0}, 10.0).has_value());
  EXPECT_FALSE(
      MovingObjectAim({-5.0, 10.0, 0.0}, {-10.0, 0.0, 0.0}, 10.0).has_value());
}

TEST(MovingObstacleGuidance, HeadOnIsPrioritisedByTheClosingSpeed) {
  // A: 200 m ahead, coming head-on at 10 m/s: closest approach in
  // 200 / 20 = 10 s. B: still, 150 m ahead: 15 s. Read as still, A would
  // be 20 s away and B chosen.
  const std::array<ObstacleBelief, 2> obstacles = {
      Moving({200.0, 5.0, 0.0}, {-10.0, 0.0, 0.0}),
      Moving({150.0, -4.0, 0.0}, Eigen::Vector3d::Zero())};
  Guidance moving(GuidanceOptions{});
  EXPECT_EQ(
      moving.Step(AlongX(10.0), obstacles, kDestination).critical_obstacle, 0);
  GuidanceOptions still_options;
  still_options.relative_velocity = false;
  Guidance still(still_options);
  EXPECT_EQ(still.Step(AlongX(10.0), obstacles, kDestination).critical_obstacle,
            1);
}

TEST(MovingObstacleGuidance, TheAimPutsTheRelativeVelocityOnATangent) {
  const UavState uav = AlongX(10.0);
  const Eigen::Vector3d r(200.0, 5.0, 0.0);
  const Eigen::Vector3d v_ob(-10.0, 0.0, 0.0);
  const std::array<ObstacleBelief, 1> obstacles = {Moving(r, v_ob)};
  Guidance g(GuidanceOptions{});
  const GuidanceDecision out = g.Step(uav, obstacles, kDestination);
  ASSERT_EQ(out.critical_obstacle, 0);
  const Eigen::Vector3d rho = out.aiming_point - uav.position;
  // The UAV flying rho at u reaches it after tau = rho_x / u; its relative
  // velocity rho / tau - V_ob is tangent to the 20 m sphere around r: its
  // line passes the centre at exactly d.
  const double tau = rho.x() / 10.0;
  const Eigen::Vector3d relative = rho / tau - v_ob;
  const double miss = r.cross(relative.normalized()).norm();
  EXPECT_NEAR(miss, 20.0, 1e-9);
  // The tangent on the side the relative velocity leans to (-y: r is at
  // +5 m), and nearer than the still aim: the object comes to meet it.
  EXPECT_LT(rho.y(), 0.0);
  EXPECT_NEAR(tau, 198.0 / 20.0, 0.1);
  EXPECT_LT(rho.x(), 110.0);
}

TEST(MovingObstacleGuidance, ACrossingObjectOnACollisionCourseIsCritical) {
  // At (200, -95, 0) crossing at 5 m/s along +y: the relative velocity
  // (10, -5, 0) passes 4.5 m from it (critical); read as still the UAV's
  // own line passes 95 m away (not critical).
  const std::array<ObstacleBelief, 1> obstacles = {
      Moving({200.0, -95.0, 0.0}, {0.0, 5.0, 0.0})};
  Guidance moving(GuidanceOptions{});
  const GuidanceDecision out =
      moving.Step(AlongX(10.0), obstacles, kDestination);
  EXPECT_EQ(out.critical_obstacle, 0);
  EXPECT_NE(out.aiming_point, kDestination);
  GuidanceOptions still_options;
  still_options.relative_velocity = false;
  Guidance still(still_options);
  EXPECT_EQ(still.Step(AlongX(10.0), obstacles, kDestination).critical_obstacle,
            -1);
}

TEST(MovingObstacleGuidance, OvertakingAndDrawingAway) {
  // 100 m ahead, 5 m off the line, flying the UAV's way at 8 m/s: the UAV
  // closes at 2 m/s (critical, closest approach in 50 s); at 12 m/s the
  // object draws away and is never critical, though as a still object it
  // would be.
  const UavState uav = AlongX(10.0);
  const std::array<ObstacleBelief, 1> slower = {
      Moving({100.0, 5.0, 0.0}, {8.0, 0.0, 0.0})};
  Guidance a(GuidanceOptions{});
  EXPECT_EQ(a.Step(uav, slower, kDestination).critical_obstacle, 0);
  const std::array<ObstacleBelief, 1> faster = {
      Moving({100.0, 5.0, 0.0}, {12.0, 0.0, 0.0})};
  Guidance b(GuidanceOptions{});
  const GuidanceDecision away = b.Step(uav, faster, kDestination);
  EXPECT_EQ(away.critical_obstacle, -1);
  EXPECT_EQ(away.aiming_point, kDestination);
}

TEST(MovingObstacleGuidance, StillBeliefsSteerBitForBitTheSame) {
  // With zero velocities, and with velocities but relative_velocity off,
  // every decision equals that of still beliefs.
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  GuidanceOptions off;
  off.relative_velocity = false;
  Guidance still(off), zero(GuidanceOptions{}), ignored(off);
  for (int i = 0; i < 500; ++i) {
    UavState uav;
    uav.velocity = {10.0 + 5.0 * uniform(gen), 3.0 * uniform(gen),
                    3.0 * uniform(gen)};
    const Eigen::Vector3d p(200.0 + 100.0 * uniform(gen), 25.0 * uniform(gen),
                            25.0 * uniform(gen));
    const Eigen::Vector3d v(5.0 * uniform(gen), 5.0 * uniform(gen), 0.0);
    const std::array<ObstacleBelief, 1> a = {ObstacleBelief{p, 20.0}};
    const std::array<ObstacleBelief, 1> b = {Moving(p, v)};
    const GuidanceDecision s = still.Step(uav, a, kDestination);  // paper
    const GuidanceDecision z = zero.Step(uav, a, kDestination);
    const GuidanceDecision g = ignored.Step(uav, b, kDestination);
    for (const GuidanceDecision* o : {&z, &g}) {
      EXPECT_EQ(o->acceleration, s.acceleration);
      EXPECT_EQ(o->aiming_point, s.aiming_point);
      EXPECT_EQ(o->critical_obstacle, s.critical_obstacle);
      EXPECT_EQ(o->side, s.side);
    }
  }
}

}  // namespace
}  // namespace avoidlab
