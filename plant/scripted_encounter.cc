#include "avoidlab/plant/scripted_encounter.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace avoidlab {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Eigen::Vector3d Horizontal(double speed, double course_deg, double vertical) {
  return {speed * std::cos(course_deg * kDegree),
          speed * std::sin(course_deg * kDegree), vertical};
}

}  // namespace

Eigen::Vector3d ScriptedObject::Position() const {
  return {position[0], position[1], position[2]};
}

Eigen::Vector3d ScriptedObject::Velocity() const {
  return Horizontal(speed, course_deg, vertical_speed);
}

void ScriptedObject::DescribeFields(FieldVisitor& v) {
  v.RealList({"position", AnyFinite(),
              "Initial position in F_I [m], three numbers (x, y, z)."},
             position);
  v.Real({"speed", NonNegative(), "m/s", "Horizontal speed."}, speed);
  v.Real({"course_deg", Closed(-360.0, 360.0), "deg",
          "Horizontal course, from +x towards +y (the azimuth's "
          "convention)."},
         course_deg);
  v.Real({"vertical_speed", AnyFinite(), "m/s", "Speed along +z."},
         vertical_speed);
}

void ScriptedOptions::DescribeFields(FieldVisitor& v) {
  v.Real({"ownship_speed", Positive(), "m/s",
          "The ownship's constant speed (benchmark: 5 kn)."},
         ownship_speed);
  v.RealList({"heading_deg", Closed(-360.0, 360.0),
              "The ownship's headings [deg], from +x towards +y, one per "
              "entry of heading_time."},
             heading_deg);
  v.RealList({"heading_time", NonNegative(),
              "When each heading begins [s]: 0 first, then increasing."},
             heading_time);
  v.Real({"duration", Positive(), "s", "The episode ends at this time."},
         duration);
  TableListMember(v,
                  {"object",
                   "The obstacles: initial position, speed, course and "
                   "vertical speed (as many as scenario.obstacles)."},
                  objects);
  v.RealList({"destination", AnyFinite(),
              "The destination in F_I [m] (x, y, z); tracked, never steered "
              "to."},
             destination);
  v.Real({"range_guess_sigma", NonNegative(), "m",
          "Std of the Gaussian error of each object's range guess "
          "(benchmark: 2 km)."},
         range_guess_sigma);
  v.Real({"range_guess_min", Positive(), "m",
          "A range guess below this is drawn again (benchmark: 0.6 km)."},
         range_guess_min);
  v.Real({"speed_sigma", Positive(), "m/s",
          "The spread of each object's speed the world's prior has, for the "
          "bounds (benchmark: 2 kn)."},
         speed_sigma);
  v.Real({"course_sigma_deg", Positive(), "deg",
          "The spread of its course, for the bounds (benchmark: pi/sqrt 12 "
          "rad)."},
         course_sigma_deg);
}

Status ScriptedOptions::Validate() const {
  if (Status s = CheckOptionFields(*this, "scenario.scripted"); !s.ok()) {
    return s;
  }
  if (heading_deg.empty() || heading_deg.size() != heading_time.size()) {
    return Status::Error(fmt::format(
        "scenario.scripted.heading_deg has {} entries and "
        "scenario.scripted.heading_time {}: one time per heading, at least "
        "one",
        heading_deg.size(), heading_time.size()));
  }
  if (heading_time.front() != 0.0) {
    return Status::Error(fmt::format(
        "scenario.scripted.heading_time[0] = {}: the schedule starts at 0",
        FormatReal(heading_time.front())));
  }
  for (std::size_t i = 1; i < heading_time.size(); ++i) {
    if (!(heading_time[i] > heading_time[i - 1])) {
      return Status::Error(fmt::format(
          "scenario.scripted.heading_time[{}] = {} is not after "
          "heading_time[{}] = {}: the schedule must increase in time",
          i, FormatReal(heading_time[i]), i - 1,
          FormatReal(heading_time[i - 1])));
    }
  }
  if (destination.size() != 3) {
    return Status::Error(fmt::format(
        "scenario.scripted.destination has {} numbers: give x, y and z",
        destination.size()));
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].position.size() != 3) {
      return Status::Error(fmt::format(
          "scenario.scripted.object[{}].position has {} numbers: give x, y "
          "and z",
          i, objects[i].position.size()));
    }
  }
  return Status::Ok();
}

Eigen::Vector3d ScriptedOptions::OwnshipVelocity(double t) const {
  std::size_t leg = 0;
  // Times are multiples of sim.dt: a leg begins at the step that reaches it.
  const double slack = 1e-9 * std::max(1.0, std::abs(t));
  while (leg + 1 < heading_time.size() && heading_time[leg + 1] <= t + slack) {
    ++leg;
  }
  return Horizontal(ownship_speed, heading_deg[leg], 0.0);
}

double ScriptedRangeGuess(const ScriptedOptions& o, double range,
                          const RandomStreams& streams, int object) {
  // Keys 2000 + 100 * attempt + object of the scenario stream.
  constexpr int kAttempts = 100;
  double guess = range;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    guess = range +
            o.range_guess_sigma * streams.Normal(Stream::kScenario, 0, 0,
                                                 2000 + 100 * attempt + object);
    if (guess >= o.range_guess_min) return guess;
  }
  return std::max(guess, o.range_guess_min);
}

}  // namespace avoidlab
