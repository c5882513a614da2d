#include "avoidlab/plant/scenario.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

namespace avoidlab {

void ScenarioOptions::DescribeFields(FieldVisitor& v) {
  EnumMember(v, "family", kEncounterFamilyNames,
             "paper: the paper's random encounters with still obstacles "
             "(eq 36); intruder: each obstacle an intruder on a straight line "
             "with a drawn closest point of approach ([scenario.intruder]); "
             "scripted: a fixed encounter with an ownship flying a heading "
             "schedule open loop ([scenario.scripted]).",
             family);
  EnumMember(v, "object_motion", kObjectMotionNames,
             "How the obstacles move: static (the paper), constant_velocity, "
             "or nearly_constant_velocity (white acceleration of density "
             "object_motion_q). The destination stands still.",
             object_motion);
  v.Real({"object_motion_q", NonNegative(), "m^2/s^3",
          "nearly_constant_velocity: the spectral density q of the white "
          "acceleration (the bearings-only benchmark: 9e-6)."},
         object_motion_q);
  IntegerMember(v,
                {"obstacles", 1, kMaxObstacles,
                 "Number of obstacles: 1 (paper Table 2), 2 (Tables 3-4) or "
                 "more. Two or more stand on the initial path, each "
                 "obstacle_spacing before the next, the last that far before "
                 "the destination; from three on the first lies beyond "
                 "obstacle_distance_min."},
                obstacles);
  v.Real({"safety_radius", Positive(), "m",
          "Safety-sphere radius d of every obstacle (not given in the paper)."},
         safety_radius);
  EnumMember(v, "nmac", kNmacVolumeNames,
             "The near-mid-air-collision volume the run record counts "
             "entries of (nmac{i}): safety_sphere (inside d of the "
             "obstacle), or cylinder (within nmac_horizontal horizontally "
             "and nmac_vertical vertically at once; the AVOIDDS preset).",
             nmac);
  v.Real({"nmac_horizontal", Positive(), "m",
          "nmac = cylinder: its radius (500 ft = 152.4)."},
         nmac_horizontal);
  v.Real({"nmac_vertical", Positive(), "m",
          "nmac = cylinder: its half-height (100 ft = 30.5)."},
         nmac_vertical);
  v.Real({"speed_u_min", Positive(), "m/s", "Lower bound of u (eq 36: 5)."},
         speed_u_min);
  v.Real({"speed_u_max", Positive(), "m/s", "Upper bound of u (eq 36: 20)."},
         speed_u_max);
  v.Real({"speed_lateral_max", NonNegative(), "m/s",
          "v and w are uniform in [-this, this] (eq 36: 5)."},
         speed_lateral_max);
  v.Real({"destination_distance_min", Positive(), "m",
          "Destination distance from the start, lower bound (paper: about "
          "600)."},
         destination_distance_min);
  v.Real({"destination_distance_max", Positive(), "m",
          "Destination distance from the start, upper bound."},
         destination_distance_max);
  v.Real({"obstacle_distance_min", Positive(), "m",
          "One obstacle: distance along the initial path, lower bound "
          "(paper: 300); three or more: the least distance of the first."},
         obstacle_distance_min);
  v.Real({"obstacle_distance_max", Positive(), "m",
          "One obstacle: distance along the initial path, upper bound "
          "(paper: 500)."},
         obstacle_distance_max);
  v.Real({"obstacle_spacing_min", Positive(), "m",
          "Two or more obstacles: each spacing obstacle 1 -> obstacle 2 -> "
          "... -> destination, lower bound (paper, two: about 100)."},
         obstacle_spacing_min);
  v.Real({"obstacle_spacing_max", Positive(), "m",
          "Two or more obstacles: each spacing, upper bound."},
         obstacle_spacing_max);
  v.Real({"lateral_offset_max_fraction", Closed(0.0, 1.0), "",
          "Obstacle offset from the initial straight path is uniform in "
          "[0, this*d], in a uniformly random direction."},
         lateral_offset_max_fraction);
  v.Real({"range_guess_error", Closed(0.0, 0.95), "",
          "Initial range guess uniform within +-this fraction of the true "
          "range (paper: 0.5)."},
         range_guess_error);
  v.Section("intruder",
            "family = intruder: the straight-line intruder encounters "
            "(defaults: the small-UAS preset).",
            [this](FieldVisitor& s) { intruder.DescribeFields(s); });
  v.Section("scripted",
            "family = scripted: the ownship's heading schedule and the "
            "objects' initial states (defaults: the moderate bearings-only "
            "benchmark).",
            [this](FieldVisitor& s) { scripted.DescribeFields(s); });
}

Status ScenarioOptions::Validate() const {
  if (Status s = CheckOptionFields(*this, "scenario"); !s.ok()) return s;
  auto ordered = [](const char* lo_key, double lo, const char* hi_key,
                    double hi) {
    return CheckOrdered("scenario", lo_key, lo, hi_key, hi);
  };
  for (Status s :
       {ordered("speed_u_min", speed_u_min, "speed_u_max", speed_u_max),
        ordered("destination_distance_min", destination_distance_min,
                "destination_distance_max", destination_distance_max),
        ordered("obstacle_distance_min", obstacle_distance_min,
                "obstacle_distance_max", obstacle_distance_max),
        ordered("obstacle_spacing_min", obstacle_spacing_min,
                "obstacle_spacing_max", obstacle_spacing_max)}) {
    if (!s.ok()) return s;
  }
  if (Status s = MotionAndFamilyAgree(); !s.ok()) return s;
  if (family == EncounterFamily::kScripted) return Status::Ok();
  if (obstacles == 1 && obstacle_distance_max >= destination_distance_min) {
    return Status::Error(fmt::format(
        "scenario.obstacle_distance_max = {} must be below "
        "scenario.destination_distance_min = {} (the obstacle lies before "
        "the destination)",
        FormatReal(obstacle_distance_max),
        FormatReal(destination_distance_min)));
  }
  // Two obstacles: two spacings fit before the destination (the paper's
  // Tables 3-4). Three or more stand in a row before the destination, the
  // first beyond obstacle_distance_min (past the pre-run's straight flight).
  if (obstacles == 2 &&
      2.0 * obstacle_spacing_max >= destination_distance_min) {
    return Status::Error(fmt::format(
        "scenario.obstacle_spacing_max = {} is too large: two spacings must "
        "fit before scenario.destination_distance_min = {}",
        FormatReal(obstacle_spacing_max),
        FormatReal(destination_distance_min)));
  }
  if (family == EncounterFamily::kPaper && obstacles >= 3 &&
      obstacle_distance_min + obstacles * obstacle_spacing_max >
          destination_distance_min) {
    return Status::Error(fmt::format(
        "scenario.obstacle_spacing_max = {} is too large for "
        "scenario.obstacles = {}: scenario.obstacle_distance_min = {} plus {} "
        "spacings must fit before scenario.destination_distance_min = {} "
        "(lower the spacing or the obstacles, or move the destination "
        "further)",
        FormatReal(obstacle_spacing_max), obstacles,
        FormatReal(obstacle_distance_min), obstacles,
        FormatReal(destination_distance_min)));
  }
  return Status::Ok();
}

Status ScenarioOptions::MotionAndFamilyAgree() const {
  const std::string_view motion =
      kObjectMotionNames[static_cast<std::size_t>(object_motion)];
  if (object_motion_q > 0.0 &&
      object_motion != ObjectMotion::kNearlyConstantVelocity) {
    return Status::Error(fmt::format(
        "scenario.object_motion_q = {} is the noise of "
        "nearly_constant_velocity motion; scenario.object_motion is {}",
        FormatReal(object_motion_q), motion));
  }
  if (family == EncounterFamily::kIntruder) {
    if (Status s = intruder.Validate(); !s.ok()) return s;
    if (object_motion == ObjectMotion::kStatic) {
      return Status::Error(
          "scenario.object_motion = static: the intruder family moves its "
          "obstacles (constant_velocity or nearly_constant_velocity)");
    }
    // The unavoided CPA lies before the destination.
    const double fastest =
        std::sqrt(speed_u_max * speed_u_max +
                  2.0 * speed_lateral_max * speed_lateral_max);
    if (intruder.time_to_cpa_max * fastest >= destination_distance_min) {
      return Status::Error(fmt::format(
          "scenario.intruder.time_to_cpa_max = {} s is too long: the fastest "
          "UAV ({} m/s) would pass scenario.destination_distance_min = {} m "
          "before the closest point of approach",
          FormatReal(intruder.time_to_cpa_max), FormatReal(fastest),
          FormatReal(destination_distance_min)));
    }
  }
  if (family == EncounterFamily::kScripted) {
    if (Status s = scripted.Validate(); !s.ok()) return s;
    if (scripted.objects.size() != static_cast<std::size_t>(obstacles)) {
      return Status::Error(fmt::format(
          "scenario.scripted.object lists {} objects and scenario.obstacles "
          "is {}: give one object per obstacle",
          scripted.objects.size(), obstacles));
    }
    for (std::size_t i = 0; i < scripted.objects.size(); ++i) {
      const ScriptedObject& o = scripted.objects[i];
      if (object_motion == ObjectMotion::kStatic &&
          (o.speed != 0.0 || o.vertical_speed != 0.0)) {
        return Status::Error(fmt::format(
            "scenario.scripted.object[{}] has a velocity (speed {} m/s, "
            "vertical_speed {} m/s) and scenario.object_motion is static: "
            "set constant_velocity or nearly_constant_velocity, or zero "
            "speeds",
            i, FormatReal(o.speed), FormatReal(o.vertical_speed)));
      }
    }
  }
  return Status::Ok();
}

namespace {

// Indices of the scenario draws (one key each, so adding a draw later does
// not shift the others).
enum Draw : std::uint64_t {
  kSpeedU = 0,
  kSpeedV,
  kSpeedW,
  kDestinationDistance,
  kObstacleDistance,
  kSpacing1,
  kSpacing2,
  kRangeGuessBase = 100,       // + object
  kOffsetMagnitudeBase = 200,  // + obstacle
  kOffsetAngleBase = 300,      // + obstacle
  kSpacingBase = 400,          // + obstacle i: spacing i -> i + 1, i < N - 2
};

}  // namespace

namespace {

// The scripted family: no draw but the range guesses.
Scenario ScriptedScenario(const ScenarioOptions& o,
                          const RandomStreams& streams) {
  const ScriptedOptions& script = o.scripted;
  Scenario s;
  s.uav.position = Eigen::Vector3d::Zero();
  s.uav.velocity = script.OwnshipVelocity(0.0);
  s.destination = {script.destination[0], script.destination[1],
                   script.destination[2]};
  for (const ScriptedObject& object : script.objects) {
    Obstacle obstacle;
    obstacle.position = object.Position();
    obstacle.velocity = object.Velocity();
    obstacle.safety_radius = o.safety_radius;
    s.obstacles.push_back(obstacle);
  }
  for (int object = 0; object < s.object_count(); ++object) {
    const double range = (s.ObjectPosition(object) - s.uav.position).norm();
    s.range_guesses.push_back(
        ScriptedRangeGuess(script, range, streams, object));
  }
  return s;
}

}  // namespace

Scenario DrawScenario(const ScenarioOptions& o, const RandomStreams& streams) {
  if (o.family == EncounterFamily::kScripted) {
    return ScriptedScenario(o, streams);
  }
  auto uniform = [&](std::uint64_t draw, double lo, double hi) {
    return streams.Uniform(Stream::kScenario, 0, 0, draw, lo, hi);
  };
  Scenario s;
  s.uav.position = Eigen::Vector3d::Zero();
  s.uav.velocity = {
      uniform(kSpeedU, o.speed_u_min, o.speed_u_max),
      uniform(kSpeedV, -o.speed_lateral_max, o.speed_lateral_max),
      uniform(kSpeedW, -o.speed_lateral_max, o.speed_lateral_max)};
  const Eigen::Vector3d along = s.uav.velocity.normalized();
  // Two unit vectors perpendicular to the path.
  const Eigen::Vector3d side =
      along.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = side.cross(along);

  const double destination_distance =
      uniform(kDestinationDistance, o.destination_distance_min,
              o.destination_distance_max);
  s.destination = destination_distance * along;

  std::vector<double> path_distances;
  if (o.obstacles == 1) {
    path_distances.push_back(uniform(kObstacleDistance, o.obstacle_distance_min,
                                     o.obstacle_distance_max));
  } else {
    // Backwards from the destination: the last obstacle a spacing before
    // it (draw kSpacing2), the one before that a spacing before the last
    // (kSpacing1: two obstacles are the paper's draws), earlier ones
    // kSpacingBase + i.
    const int n = o.obstacles;
    path_distances.resize(static_cast<std::size_t>(n));
    double at =
        destination_distance -
        uniform(kSpacing2, o.obstacle_spacing_min, o.obstacle_spacing_max);
    for (int i = n - 1; i >= 0; --i) {
      path_distances[static_cast<std::size_t>(i)] = at;
      if (i == 0) break;
      const std::uint64_t draw =
          i == n - 1 ? kSpacing1
                     : kSpacingBase + static_cast<std::uint64_t>(i - 1);
      at -= uniform(draw, o.obstacle_spacing_min, o.obstacle_spacing_max);
    }
  }
  for (std::size_t i = 0;
       o.family == EncounterFamily::kPaper && i < path_distances.size(); ++i) {
    const double offset =
        uniform(kOffsetMagnitudeBase + i, 0.0,
                o.lateral_offset_max_fraction * o.safety_radius);
    const double angle =
        uniform(kOffsetAngleBase + i, 0.0, 2.0 * std::numbers::pi);
    Obstacle obstacle;
    obstacle.position =
        path_distances[i] * along +
        offset * (std::cos(angle) * side + std::sin(angle) * up);
    obstacle.safety_radius = o.safety_radius;
    s.obstacles.push_back(obstacle);
  }
  for (int i = 0; o.family == EncounterFamily::kIntruder && i < o.obstacles;
       ++i) {
    const IntruderState intruder = DrawIntruder(o.intruder, s.uav, streams, i);
    Obstacle obstacle;
    obstacle.position = intruder.position;
    obstacle.velocity = intruder.velocity;
    obstacle.safety_radius = o.safety_radius;
    s.obstacles.push_back(obstacle);
  }
  for (int object = 0; object < s.object_count(); ++object) {
    const double range = (s.ObjectPosition(object) - s.uav.position).norm();
    s.range_guesses.push_back(
        range * (1.0 + uniform(kRangeGuessBase + object, -o.range_guess_error,
                               o.range_guess_error)));
  }
  return s;
}

}  // namespace avoidlab
