#pragma once

// How the world moves its objects (docs/world.md, Object motion). The
// state of an object is its inertial position p and velocity v; over a step
// of dt
//   static                    p, v = 0 stay (the paper's obstacles)
//   constant_velocity         p += v dt
//   nearly_constant_velocity  [p; v] = F [p; v] + w, w ~ N(0, Q) per axis,
//                             F = [1 dt; 0 1], Q = q [dt^3/3 dt^2/2;
//                             dt^2/2 dt] (white acceleration of spectral
//                             density q, discretised exactly)
// The noise is drawn from its own stream (Stream::kObjectMotion), one key
// per object and step, so switching it on leaves every other draw as it
// was.

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "avoidlab/plant/random_streams.h"

namespace avoidlab {

enum class ObjectMotion {
  kStatic = 0,
  kConstantVelocity = 1,
  kNearlyConstantVelocity = 2
};
inline constexpr std::array<std::string_view, 3> kObjectMotionNames = {
    "static", "constant_velocity", "nearly_constant_velocity"};

// The exact discrete-time model of one step.
struct ObjectMotionModel {
  ObjectMotion motion = ObjectMotion::kStatic;
  double q = 0.0;  // white-acceleration spectral density [m^2/s^3]

  bool moves() const { return motion != ObjectMotion::kStatic; }
  // F of the stacked state [p; v] over dt.
  Eigen::Matrix<double, 6, 6> Transition(double dt) const;
  // Q of the stacked state over dt (zero unless nearly_constant_velocity).
  Eigen::Matrix<double, 6, 6> Noise(double dt) const;
  // Moves (p, v) over dt; `normals` are six standard normal draws, used
  // only by nearly_constant_velocity (per axis: position, then velocity).
  void Advance(double dt, const Eigen::Matrix<double, 6, 1>& normals,
               Eigen::Vector3d& p, Eigen::Vector3d& v) const;
};

// The six standard normals of object `object` at step `step`.
Eigen::Matrix<double, 6, 1> ObjectMotionNormals(const RandomStreams& streams,
                                                int object, long long step);

}  // namespace avoidlab
