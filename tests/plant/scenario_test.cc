#include "avoidlab/plant/scenario.h"

#include <gtest/gtest.h>

namespace avoidlab {
namespace {

// Distance of point p from the straight line through the origin along `dir`.
double DistanceFromPath(const Eigen::Vector3d& p, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d along = dir.normalized();
  return (p - p.dot(along) * along).norm();
}

TEST(Scenario, OneObstacleObstructsThePath) {
  ScenarioOptions o;
  for (std::uint64_t run = 0; run < 500; ++run) {
    const Scenario s = DrawScenario(o, RandomStreams(5, run));
    const Eigen::Vector3d V = s.uav.velocity;
    EXPECT_GE(V.x(), o.speed_u_min);
    EXPECT_LE(V.x(), o.speed_u_max);
    EXPECT_LE(std::abs(V.y()), o.speed_lateral_max);
    EXPECT_LE(std::abs(V.z()), o.speed_lateral_max);
    ASSERT_EQ(s.obstacles.size(), 1u);
    EXPECT_NEAR(DistanceFromPath(s.destination, V), 0.0, 1e-9);
    EXPECT_GE(s.destination.norm(), o.destination_distance_min);
    EXPECT_LE(s.destination.norm(), o.destination_distance_max);
    const Eigen::Vector3d ob = s.obstacles[0].position;
    const double along = ob.dot(V.normalized());
    EXPECT_GE(along, o.obstacle_distance_min);
    EXPECT_LE(along, o.obstacle_distance_max);
    EXPECT_LE(DistanceFromPath(ob, V),
              o.lateral_offset_max_fraction * o.safety_radius + 1e-9);
    ASSERT_EQ(s.range_guesses.size(), 2u);
    for (int j = 0; j < s.object_count(); ++j) {
      const double truth = s.ObjectPosition(j).norm();
      EXPECT_GE(s.range_guesses[j], truth * (1 - o.range_guess_error));
      EXPECT_LE(s.range_guesses[j], truth * (1 + o.range_guess_error));
    }
  }
}

TEST(Scenario, TwoObstaclesAboutHundredMetresApart) {
  ScenarioOptions o;
  o.obstacles = 2;
  ASSERT_TRUE(o.Validate().ok());
  for (std::uint64_t run = 0; run < 500; ++run) {
    const Scenario s = DrawScenario(o, RandomStreams(6, run));
    ASSERT_EQ(s.obstacles.size(), 2u);
    const Eigen::Vector3d along = s.uav.velocity.normalized();
    const double d1 = s.obstacles[0].position.dot(along);
    const double d2 = s.obstacles[1].position.dot(along);
    const double dd = s.destination.dot(along);
    EXPECT_GE(d2 - d1, o.obstacle_spacing_min - 1e-9);
    EXPECT_LE(d2 - d1, o.obstacle_spacing_max + 1e-9);
    EXPECT_GE(dd - d2, o.obstacle_spacing_min - 1e-9);
    EXPECT_LE(dd - d2, o.obstacle_spacing_max + 1e-9);
  }
}

TEST(Scenario, SameKeySameEncounter) {
  ScenarioOptions o;
  const Scenario a = DrawScenario(o, RandomStreams(11, 3));
  const Scenario b = DrawScenario(o, RandomStreams(11, 3));
  EXPECT_EQ(a.uav.velocity, b.uav.velocity);
  EXPECT_EQ(a.obstacles[0].position, b.obstacles[0].position);
  EXPECT_EQ(a.range_guesses, b.range_guesses);
  const Scenario c = DrawScenario(o, RandomStreams(11, 4));
  EXPECT_NE(a.uav.velocity, c.uav.velocity);
}

TEST(Scenario, ValidationNamesKeys) {
  ScenarioOptions o;
  o.speed_u_min = 30.0;
  EXPECT_NE(o.Validate().reason().find("scenario.speed_u_min"),
            std::string::npos);
  o = ScenarioOptions{};
  o.obstacles = kMaxObstacles + 1;
  Status s = o.Validate();
  EXPECT_NE(s.reason().find("scenario.obstacles"), std::string::npos);
  EXPECT_NE(s.reason().find("[1, 8]"), std::string::npos) << s.reason();
  // 300 m and eight spacings of up to 110 m do not fit before 550 m.
  o.obstacles = 8;
  s = o.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("scenario.obstacle_spacing_max = 110"),
            std::string::npos)
      << s.reason();
  o.obstacle_spacing_max = 68.0;
  o.obstacle_spacing_min = 60.0;
  EXPECT_FALSE(o.Validate().ok());
  o.destination_distance_min = 900.0;
  o.destination_distance_max = 1000.0;
  EXPECT_TRUE(o.Validate().ok()) << o.Validate().reason();
}

// N obstacles stand in a row on the initial path, each a spacing before
// the next and the last a spacing before the destination; the last two
// are placed by the two-obstacle scenario's draws.
TEST(Scenario, EightObstaclesInARow) {
  ScenarioOptions o;
  o.obstacles = 8;
  o.obstacle_spacing_min = 60.0;
  o.obstacle_spacing_max = 68.0;
  o.destination_distance_min = 900.0;
  o.destination_distance_max = 1000.0;
  ASSERT_TRUE(o.Validate().ok()) << o.Validate().reason();
  for (std::uint64_t run = 0; run < 200; ++run) {
    const Scenario s = DrawScenario(o, RandomStreams(6, run));
    ASSERT_EQ(s.obstacles.size(), 8u);
    ASSERT_EQ(s.range_guesses.size(), 9u);
    const Eigen::Vector3d along = s.uav.velocity.normalized();
    double previous = 0.0;
    for (const Obstacle& ob : s.obstacles) {
      const double at = ob.position.dot(along);
      if (&ob != &s.obstacles.front()) {
        EXPECT_GE(at - previous, o.obstacle_spacing_min - 1e-9);
        EXPECT_LE(at - previous, o.obstacle_spacing_max + 1e-9);
      } else {
        EXPECT_GE(at, o.obstacle_distance_min - 1e-9);
      }
      EXPECT_LE(DistanceFromPath(ob.position, s.uav.velocity),
                o.lateral_offset_max_fraction * o.safety_radius + 1e-9);
      previous = at;
    }
    const double to_destination = s.destination.dot(along) - previous;
    EXPECT_GE(to_destination, o.obstacle_spacing_min - 1e-9);
    EXPECT_LE(to_destination, o.obstacle_spacing_max + 1e-9);
  }
  // The last two of N are the two-obstacle scenario's draws.
  ScenarioOptions two = o;
  two.obstacles = 2;
  const Scenario a = DrawScenario(two, RandomStreams(6, 1));
  const Scenario b = DrawScenario(o, RandomStreams(6, 1));
  const Eigen::Vector3d along = a.uav.velocity.normalized();
  EXPECT_NEAR(a.obstacles[1].position.dot(along),
              b.obstacles[7].position.dot(along), 1e-9);
  EXPECT_NEAR(a.obstacles[0].position.dot(along),
              b.obstacles[6].position.dot(along), 1e-9);
}

}  // namespace
}  // namespace avoidlab
