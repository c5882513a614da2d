#pragma once

// The encounter of one run, drawn by a family (docs/world.md):
//   paper     the paper's random test environment (Simulation Results, eq
//             36): the UAV starts at the origin of F_I with a random
//             velocity, the destination lies about 600 m ahead along the
//             initial velocity, and one obstacle (300-500 m ahead) or two
//             obstacles (about 100 m apart, the destination about 100 m
//             beyond the second) obstruct the straight path; they stand
//             still.
//   intruder  the same UAV and destination; each obstacle is an intruder
//             on a straight line whose closest point of approach to the
//             unavoided UAV is drawn (intruder_encounter.h).
//   scripted  a fixed encounter: an ownship flying a schedule of headings
//             open loop and objects with given initial states
//             (scripted_encounter.h), the bearings-only benchmark's kind.

#include <Eigen/Core>
#include <array>
#include <string_view>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/plant/intruder_encounter.h"
#include "avoidlab/plant/object_motion.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/scripted_encounter.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

enum class EncounterFamily { kPaper = 0, kIntruder = 1, kScripted = 2 };
inline constexpr std::array<std::string_view, 3> kEncounterFamilyNames = {
    "paper", "intruder", "scripted"};

// The near-mid-air-collision (NMAC) volume around each obstacle that the
// run record counts entries of: the safety sphere of radius d, or a
// vertical cylinder (the detect-and-avoid convention: 500 ft horizontally,
// 100 ft vertically).
enum class NmacVolume { kSafetySphere = 0, kCylinder = 1 };
inline constexpr std::array<std::string_view, 2> kNmacVolumeNames = {
    "safety_sphere", "cylinder"};

// The most obstacles a scenario holds.
inline constexpr int kMaxObstacles = 8;

struct ScenarioOptions {
  EncounterFamily family = EncounterFamily::kPaper;
  // How the obstacles move (the destination stands still).
  ObjectMotion object_motion = ObjectMotion::kStatic;
  double object_motion_q = 0.0;  // nearly_constant_velocity q [m^2/s^3]
  int obstacles = 1;  // 1 (Table 2), 2 (Tables 3-4), up to kMaxObstacles
  double safety_radius = 20.0;  // d [m]
  NmacVolume nmac = NmacVolume::kSafetySphere;
  double nmac_horizontal = 152.4;  // cylinder radius [m]
  double nmac_vertical = 30.5;     // cylinder half-height [m]
  double speed_u_min = 5.0;        // eq 36
  double speed_u_max = 20.0;
  double speed_lateral_max = 5.0;           // |v|, |w| <= this (eq 36)
  double destination_distance_min = 550.0;  // "about 600 m"
  double destination_distance_max = 650.0;
  double obstacle_distance_min = 300.0;  // one obstacle, along the path
  double obstacle_distance_max = 500.0;
  double obstacle_spacing_min = 90.0;  // two obstacles: "about 100 m"
  double obstacle_spacing_max = 110.0;
  double lateral_offset_max_fraction = 0.5;  // offset from the path, x d
  double range_guess_error = 0.5;            // guess within +-50 % of truth
  IntruderOptions intruder;                  // family = intruder
  ScriptedOptions scripted;                  // family = scripted

  ObjectMotionModel motion_model() const {
    return {object_motion, object_motion_q};
  }
  void DescribeFields(FieldVisitor& v);
  Status Validate() const;

 private:
  // The family's own section, and what it needs of object_motion.
  Status MotionAndFamilyAgree() const;
};

struct Obstacle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double safety_radius = 0.0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // [m/s]
};

struct Scenario {
  UavState uav;  // initial state; position is the origin of F_I
  // The obstacles at the start; an episode moves its own copy
  // (ObjectMotionModel).
  std::vector<Obstacle> obstacles;
  Eigen::Vector3d destination = Eigen::Vector3d::Zero();
  // Initial range guesses, one per object: obstacles first, then the
  // destination (the object order used everywhere).
  std::vector<double> range_guesses;

  int object_count() const { return static_cast<int>(obstacles.size()) + 1; }
  int destination_index() const { return static_cast<int>(obstacles.size()); }
  Eigen::Vector3d ObjectPosition(int object) const {
    return object == destination_index() ? destination
                                         : obstacles[object].position;
  }
  // The destination stands still.
  Eigen::Vector3d ObjectVelocity(int object) const {
    return object == destination_index() ? Eigen::Vector3d::Zero()
                                         : obstacles[object].velocity;
  }
};

// Draws the encounter of run `streams.run()` from the scenario stream.
Scenario DrawScenario(const ScenarioOptions& options,
                      const RandomStreams& streams);

}  // namespace avoidlab
