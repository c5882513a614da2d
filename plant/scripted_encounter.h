#pragma once

// The scripted encounter family (docs/world.md, Encounter families): no
// draw but the range guesses. The ownship starts at the origin of F_I and
// flies open loop -- guidance never steers it -- at a constant speed on a
// schedule of headings: heading_deg[i] from heading_time[i] on, the
// azimuth convention of the bearings (measured from +x towards +y, so with
// F_I = north, east, down a heading is a course from north), the velocity
// changing at the step that reaches the time. Each object starts at a
// given position with a given speed, course and vertical speed. The
// bearings-only benchmark (experiments/studies/bearings_only_benchmark_*)
// is of this family.

#include <Eigen/Core>
#include <numbers>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/plant/random_streams.h"

namespace avoidlab {

// Defaults: the moderate bearings-only benchmark scenario (Ristic,
// Arulampalam & Gordon 2004, ch. 6) in metres, knots of 0.514 m/s.
struct ScriptedObject {
  std::vector<double> position = {850.0, 4920.0, 0.0};  // [m] in F_I
  double speed = 2.056;                                 // [m/s] (4 kn)
  double course_deg = -140.0;
  double vertical_speed = 0.0;  // along +z [m/s]

  Eigen::Vector3d Position() const;
  Eigen::Vector3d Velocity() const;
  void DescribeFields(FieldVisitor& v);
};

struct ScriptedOptions {
  double ownship_speed = 2.57;  // [m/s] (5 kn)
  std::vector<double> heading_deg = {140.0, 110.0, 80.0, 50.0, 20.0};
  std::vector<double> heading_time = {0.0, 780.0, 840.0, 900.0, 960.0};
  double duration = 1920.0;  // the episode ends here [s]
  std::vector<ScriptedObject> objects = {ScriptedObject{}};
  std::vector<double> destination = {10000.0, 0.0, 0.0};  // [m]
  // The range guess of each object: its true range plus a Gaussian error
  // of this std, drawn again while below range_guess_min.
  double range_guess_sigma = 2000.0;  // [m]
  double range_guess_min = 600.0;     // [m]
  // What the bounds take the world to know of each object's velocity
  // (metrics/world_prior.h): a speed std and a course std.
  double speed_sigma = 1.028;  // [m/s] (2 kn)
  double course_sigma_deg = 180.0 / (2.0 * std::numbers::sqrt3);  // pi/sqrt 12

  void DescribeFields(FieldVisitor& v);
  Status Validate() const;

  // The ownship's velocity over the step that starts at time t.
  Eigen::Vector3d OwnshipVelocity(double t) const;
};

// The range guess of object `object` at true range `range`.
double ScriptedRangeGuess(const ScriptedOptions& options, double range,
                          const RandomStreams& streams, int object);

}  // namespace avoidlab
