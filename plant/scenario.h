#pragma once

// The paper's random test environment (Simulation Results, eq 36): the UAV
// starts at the origin of F_I with a random velocity, the destination lies
// about 600 m ahead along the initial velocity, and one obstacle (300-500 m
// ahead) or two obstacles (about 100 m apart, the destination about 100 m
// beyond the second) obstruct the straight path.

#include <Eigen/Core>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

struct ScenarioOptions {
  int obstacles = 1;            // 1 (Table 2) or 2 (Tables 3-4)
  double safety_radius = 20.0;  // d [m]
  double speed_u_min = 5.0;     // eq 36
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

  void DescribeFields(FieldVisitor& v);
  Status Validate() const;
};

struct Obstacle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double safety_radius = 0.0;
};

struct Scenario {
  UavState uav;  // initial state; position is the origin of F_I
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
};

// Draws the encounter of run `streams.run()` from the scenario stream.
Scenario DrawScenario(const ScenarioOptions& options,
                      const RandomStreams& streams);

}  // namespace avoidlab
