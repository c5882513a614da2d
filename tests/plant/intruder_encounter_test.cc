#include "avoidlab/plant/intruder_encounter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "avoidlab/plant/scenario.h"

namespace avoidlab {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

ScenarioOptions IntruderScenario() {
  ScenarioOptions o;
  o.family = EncounterFamily::kIntruder;
  o.object_motion = ObjectMotion::kConstantVelocity;
  return o;
}

// Flying the unavoided straight lines, the horizontal separation is
// smallest at t_cpa and equals the drawn HMD there, the vertical offset is
// the VMD, and speed and encounter angle are in their ranges.
TEST(IntruderEncounter, TheUnavoidedPathsMeetAsDrawn) {
  ScenarioOptions o = IntruderScenario();
  o.obstacles = 2;
  ASSERT_TRUE(o.Validate().ok()) << o.Validate().reason();
  const IntruderOptions& in = o.intruder;
  int left = 0;
  for (std::uint64_t run = 0; run < 300; ++run) {
    const Scenario s = DrawScenario(o, RandomStreams(11, run));
    ASSERT_EQ(s.obstacles.size(), 2u);
    for (const Obstacle& ob : s.obstacles) {
      EXPECT_EQ(ob.safety_radius, o.safety_radius);
      const Eigen::Vector3d v = ob.velocity;
      EXPECT_EQ(v.z(), 0.0);
      const double speed = v.head<2>().norm();
      EXPECT_GE(speed, in.speed_min - 1e-9);
      EXPECT_LE(speed, in.speed_max + 1e-9);
      double angle = std::atan2(v.y(), v.x()) -
                     std::atan2(s.uav.velocity.y(), s.uav.velocity.x());
      angle = std::fmod(angle / kDegree + 720.0, 360.0);
      EXPECT_GE(angle, in.angle_min_deg - 1e-6);
      EXPECT_LE(angle, in.angle_max_deg + 1e-6);
      // The horizontal relative motion r(t) = r0 + w t; its closest
      // point is at t* = -r0.w / |w|^2.
      const Eigen::Vector3d r0 = ob.position - s.uav.position;
      const Eigen::Vector2d w = (v - s.uav.velocity).head<2>();
      const double t_cpa = -r0.head<2>().dot(w) / w.squaredNorm();
      EXPECT_GE(t_cpa, in.time_to_cpa_min - 1e-6);
      EXPECT_LE(t_cpa, in.time_to_cpa_max + 1e-6);
      const Eigen::Vector3d at_cpa = r0 + (v - s.uav.velocity) * t_cpa;
      const double hmd = at_cpa.head<2>().norm();
      EXPECT_GE(hmd, in.hmd_min - 1e-6);
      EXPECT_LE(hmd, in.hmd_max + 1e-6);
      EXPECT_NEAR(at_cpa.z(), std::clamp(at_cpa.z(), in.vmd_min, in.vmd_max),
                  1e-9);
      // The side: the miss lies left of the relative velocity or right.
      left += w.x() * at_cpa.y() - w.y() * at_cpa.x() > 0.0;
    }
  }
  // A fair side: 600 intruders, within 4.5 standard deviations of 300.
  EXPECT_NEAR(left, 300, 4.5 * std::sqrt(150.0));
}

// The paper family's draws are untouched: its obstacles and range guesses
// are the same whatever the intruder settings say.
TEST(IntruderEncounter, ThePaperFamilyIgnoresIt) {
  ScenarioOptions paper;
  ScenarioOptions other = paper;
  other.intruder.speed_max = 99.0;
  for (std::uint64_t run = 0; run < 20; ++run) {
    const Scenario a = DrawScenario(paper, RandomStreams(1, run));
    const Scenario b = DrawScenario(other, RandomStreams(1, run));
    EXPECT_EQ(a.obstacles[0].position, b.obstacles[0].position);
    EXPECT_EQ(a.obstacles[0].velocity, Eigen::Vector3d::Zero());
    EXPECT_EQ(a.range_guesses, b.range_guesses);
  }
}

TEST(IntruderEncounter, RefusalsNameTheKey) {
  auto reason = [](auto edit) {
    ScenarioOptions o = IntruderScenario();
    edit(o);
    const Status s = o.Validate();
    return s.ok() ? std::string("ok") : s.reason();
  };
  EXPECT_NE(reason([](ScenarioOptions& o) { o.intruder.hmd_min = 50.0; })
                .find("scenario.intruder.hmd_min = 50 must not exceed "
                      "scenario.intruder.hmd_max = 10"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.object_motion = ObjectMotion::kStatic;
            }).find("scenario.object_motion = static"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.intruder.time_to_cpa_max = 30.0;
            }).find("scenario.intruder.time_to_cpa_max = 30 s is too long"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.object_motion_q = 1.0;
            }).find("scenario.object_motion_q = 1"),
            std::string::npos);
  EXPECT_EQ(reason([](ScenarioOptions&) {}), "ok");
}

}  // namespace
}  // namespace avoidlab
