#include "avoidlab/plant/intruder_encounter.h"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

namespace avoidlab {

void IntruderOptions::DescribeFields(FieldVisitor& v) {
  v.Real({"speed_min", Positive(), "m/s",
          "Intruder ground speed, lower bound (AVOIDDS: 60)."},
         speed_min);
  v.Real({"speed_max", Positive(), "m/s",
          "Intruder ground speed, upper bound (AVOIDDS: 70)."},
         speed_max);
  v.Real({"hmd_min", NonNegative(), "m",
          "Horizontal miss distance at the CPA of the unavoided paths, lower "
          "bound (AVOIDDS: 0)."},
         hmd_min);
  v.Real({"hmd_max", NonNegative(), "m",
          "Horizontal miss distance, upper bound (AVOIDDS: 100)."},
         hmd_max);
  v.Real({"vmd_min", AnyFinite(), "m",
          "Vertical miss distance (intruder above the UAV along +z), lower "
          "bound (AVOIDDS: -30)."},
         vmd_min);
  v.Real({"vmd_max", AnyFinite(), "m",
          "Vertical miss distance, upper bound (AVOIDDS: 30)."},
         vmd_max);
  v.Real({"angle_min_deg", Closed(0.0, 360.0), "deg",
          "Encounter angle, the intruder's heading minus the UAV's (180: "
          "head on), lower bound (AVOIDDS: 100)."},
         angle_min_deg);
  v.Real({"angle_max_deg", Closed(0.0, 360.0), "deg",
          "Encounter angle, upper bound (AVOIDDS: 260)."},
         angle_max_deg);
  v.Real({"time_to_cpa_min", Positive(), "s",
          "Time from the start to the CPA, lower bound (AVOIDDS: 40)."},
         time_to_cpa_min);
  v.Real({"time_to_cpa_max", Positive(), "s",
          "Time to the CPA, upper bound (AVOIDDS: 40)."},
         time_to_cpa_max);
}

Status IntruderOptions::Validate() const {
  if (Status s = CheckOptionFields(*this, "scenario.intruder"); !s.ok()) {
    return s;
  }
  auto ordered = [](const char* lo_key, double lo, const char* hi_key,
                    double hi) {
    return CheckOrdered("scenario.intruder", lo_key, lo, hi_key, hi);
  };
  for (Status s :
       {ordered("speed_min", speed_min, "speed_max", speed_max),
        ordered("hmd_min", hmd_min, "hmd_max", hmd_max),
        ordered("vmd_min", vmd_min, "vmd_max", vmd_max),
        ordered("angle_min_deg", angle_min_deg, "angle_max_deg", angle_max_deg),
        ordered("time_to_cpa_min", time_to_cpa_min, "time_to_cpa_max",
                time_to_cpa_max)}) {
    if (!s.ok()) return s;
  }
  return Status::Ok();
}

namespace {

// Keys of the intruder draws in the scenario stream, + 8 * obstacle.
enum IntruderDraw : std::uint64_t {
  kIntruderBase = 1000,
  kSpeed = 0,
  kHmd,
  kVmd,
  kAngle,
  kTimeToCpa,
  kSide,
};

}  // namespace

IntruderState DrawIntruder(const IntruderOptions& o, const UavState& uav,
                           const RandomStreams& streams, int index) {
  auto uniform = [&](std::uint64_t draw, double lo, double hi) {
    return streams.Uniform(
        Stream::kScenario, 0, 0,
        kIntruderBase + 8 * static_cast<std::uint64_t>(index) + draw, lo, hi);
  };
  constexpr double kDegree = std::numbers::pi / 180.0;
  const double speed = uniform(kSpeed, o.speed_min, o.speed_max);
  const double hmd = uniform(kHmd, o.hmd_min, o.hmd_max);
  const double vmd = uniform(kVmd, o.vmd_min, o.vmd_max);
  const double angle =
      uniform(kAngle, o.angle_min_deg, o.angle_max_deg) * kDegree;
  const double t_cpa =
      uniform(kTimeToCpa, o.time_to_cpa_min, o.time_to_cpa_max);
  const double side = uniform(kSide, 0.0, 1.0) < 0.5 ? -1.0 : 1.0;

  const Eigen::Vector2d own_h = uav.velocity.head<2>();
  const double heading = std::atan2(own_h.y(), own_h.x()) + angle;
  IntruderState s;
  s.velocity = {speed * std::cos(heading), speed * std::sin(heading), 0.0};
  // The horizontal miss direction: perpendicular to the horizontal relative
  // velocity (to the UAV's heading when they fly alike).
  Eigen::Vector2d relative = s.velocity.head<2>() - own_h;
  if (relative.norm() < 1e-9) relative = own_h;
  if (relative.norm() < 1e-9) relative = Eigen::Vector2d::UnitX();
  const Eigen::Vector2d normal =
      side * Eigen::Vector2d(-relative.y(), relative.x()).normalized();
  const Eigen::Vector3d uav_at_cpa = uav.position + uav.velocity * t_cpa;
  const Eigen::Vector3d intruder_at_cpa =
      uav_at_cpa + Eigen::Vector3d(hmd * normal.x(), hmd * normal.y(), vmd);
  s.position = intruder_at_cpa - s.velocity * t_cpa;
  return s;
}

}  // namespace avoidlab
