#include "avoidlab/plant/scripted_encounter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "avoidlab/plant/scenario.h"

namespace avoidlab {
namespace {

ScenarioOptions Scripted() {
  ScenarioOptions o;
  o.family = EncounterFamily::kScripted;
  o.object_motion = ObjectMotion::kNearlyConstantVelocity;
  o.object_motion_q = 9e-6;
  return o;
}

// The default schedule is the moderate benchmark's: 140 deg, then 110, 80,
// 50 and 20 from 780, 840, 900 and 960 s.
TEST(ScriptedEncounter, HeadingsChangeAtTheirTimes) {
  const ScriptedOptions o;
  auto heading = [&](double t) {
    const Eigen::Vector3d v = o.OwnshipVelocity(t);
    EXPECT_NEAR(v.norm(), o.ownship_speed, 1e-12);
    return std::atan2(v.y(), v.x()) * 180.0 / std::numbers::pi;
  };
  EXPECT_NEAR(heading(0.0), 140.0, 1e-9);
  EXPECT_NEAR(heading(779.0), 140.0, 1e-9);
  EXPECT_NEAR(heading(13 * 60.0), 110.0, 1e-9);
  EXPECT_NEAR(heading(14 * 60.0), 80.0, 1e-9);
  EXPECT_NEAR(heading(15 * 60.0), 50.0, 1e-9);
  EXPECT_NEAR(heading(16 * 60.0), 20.0, 1e-9);
  EXPECT_NEAR(heading(1900.0), 20.0, 1e-9);
}

TEST(ScriptedEncounter, TheScenarioIsTheScript) {
  const ScenarioOptions o = Scripted();
  ASSERT_TRUE(o.Validate().ok()) << o.Validate().reason();
  const Scenario s = DrawScenario(o, RandomStreams(1, 4));
  EXPECT_EQ(s.uav.position, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.uav.velocity, o.scripted.OwnshipVelocity(0.0));
  ASSERT_EQ(s.obstacles.size(), 1u);
  EXPECT_EQ(s.obstacles[0].position, Eigen::Vector3d(850.0, 4920.0, 0.0));
  EXPECT_NEAR(s.obstacles[0].velocity.norm(), 2.056, 1e-12);
  EXPECT_EQ(s.destination, Eigen::Vector3d(10000.0, 0.0, 0.0));
  // Range guesses: Gaussian about the truth, never below the minimum.
  double sum = 0.0, sum2 = 0.0;
  const int n = 4000;
  const double truth = s.obstacles[0].position.norm();
  for (int run = 0; run < n; ++run) {
    const Scenario r = DrawScenario(o, RandomStreams(2, run));
    EXPECT_GE(r.range_guesses[0], o.scripted.range_guess_min);
    sum += r.range_guesses[0] - truth;
    sum2 += (r.range_guesses[0] - truth) * (r.range_guesses[0] - truth);
  }
  // 4.99 km against a 2 km std: the redraw below 0.6 km cuts 1.4 % of the
  // left tail; mean and std within 5 % of the Gaussian's.
  EXPECT_NEAR(sum / n, 0.0, 0.05 * o.scripted.range_guess_sigma);
  EXPECT_NEAR(std::sqrt(sum2 / n), o.scripted.range_guess_sigma,
              0.05 * o.scripted.range_guess_sigma);
}

TEST(ScriptedEncounter, RefusalsNameTheKey) {
  auto reason = [](auto edit) {
    ScenarioOptions o = Scripted();
    edit(o);
    const Status s = o.Validate();
    return s.ok() ? std::string("ok") : s.reason();
  };
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.scripted.heading_time = {0.0, 900.0, 840.0, 950.0, 960.0};
            })
                .find("scenario.scripted.heading_time[2] = 840 is not after "
                      "heading_time[1] = 900"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.scripted.heading_time = {5.0, 780.0, 840.0, 900.0, 960.0};
            }).find("scenario.scripted.heading_time[0] = 5"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.scripted.heading_deg.pop_back();
            }).find("scenario.scripted.heading_deg has 4 entries"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.object_motion = ObjectMotion::kStatic;
              o.object_motion_q = 0.0;
            }).find("scenario.scripted.object[0] has a velocity"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) { o.obstacles = 2; })
                .find("scenario.scripted.object lists 1 objects and "
                      "scenario.obstacles is 2"),
            std::string::npos);
  EXPECT_NE(reason([](ScenarioOptions& o) {
              o.scripted.objects[0].position = {1.0, 2.0};
            }).find("scenario.scripted.object[0].position has 2 numbers"),
            std::string::npos);
  EXPECT_EQ(reason([](ScenarioOptions&) {}), "ok");
  // Zero speeds fly in a static world.
  EXPECT_EQ(reason([](ScenarioOptions& o) {
              o.object_motion = ObjectMotion::kStatic;
              o.object_motion_q = 0.0;
              o.scripted.objects[0].speed = 0.0;
            }),
            "ok");
}

}  // namespace
}  // namespace avoidlab
