#include "avoidlab/guidance/guidance.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "avoidlab/guidance/collision_cone.h"
#include "avoidlab/guidance/moving_object_aim.h"
#include "avoidlab/guidance/uncertainty_inflation.h"

namespace avoidlab {

void GuidanceOptions::DescribeFields(FieldVisitor& v) {
  EnumMember(v, "law", kGuidanceLawNames,
             "Guidance law: dgg (eq 33) or ngg (eq 32).", law);
  v.Real({"n_g", OpenClosed(0.0, 100.0), "",
          "Gain schedule k = min(n_g / t_go, k_max), t_go = rho_x / u "
          "(docs/NOTES.md §3); n_g > 1 is needed for k > 1/t_go.",
          OnRequest(SearchLog(1.5, 30.0))},
         n_g);
  v.Real({"k_max", OpenClosed(0.0, 100.0), "1/s",
          "Upper limit of the scheduled gain k (docs/NOTES.md §3).",
          OnRequest(SearchLog(0.5, 20.0))},
         k_max);
  EnumMember(v, "ngg_gain", kNggGainNames,
             "NGG gain k_hat: uncorrelated k sqrt(u^2+v^2) (the paper's "
             "results) or correlated by eq 34-35 (NGG equals DGG).",
             ngg_gain);
  v.Real({"acceleration_limit", Positive(), "m/s^2",
          "Per-axis limit applied to the commanded a_y, a_z (paper: 20)."},
         acceleration_limit);
  v.Boolean({"latch",
             "Keep the chosen obstacle and side until the obstacle is passed "
             "or the destination line of sight leaves its cone "
             "(docs/NOTES.md §2)."},
            latch);
  v.Real({"coast_distance", NonNegative(), "m",
          "Zero command while the aiming vector's x component is below "
          "this."},
         coast_distance);
  v.Boolean({"relative_velocity",
             "Steer on each object's velocity belief (the truth's, or a "
             "moving-state estimator's): the collision cone of the relative "
             "velocity and an aim that leads the object (docs/NOTES.md §2.1); "
             "false: every object as if still, as in the paper. Still "
             "beliefs steer the same either way."},
            relative_velocity);
  v.Real({"radius_margin", Closed(0.0, 1.0), "",
          "Each object is avoided with its safety radius times (1 + this), "
          "before any z inflation: a margin for the discrete-time guidance, "
          "whose tangent aim ends a pass up to a few per cent inside the "
          "sphere it aims at. 0 = the paper's d."},
         radius_margin);
  v.Real({"z_position", NonNegative(), "",
          "Uncertainty-aware guidance: each object's safety radius grows by "
          "z_position times its estimate's position std across the line of "
          "sight (DAIDALUS uses 1.5 horizontally); 0 = the paper's radius. "
          "Guidance on the truth has no uncertainty to add.",
          OnRequest(SearchLinear(0.0, 3.0))},
         z_position);
  v.Real({"z_velocity", NonNegative(), "",
          "Uncertainty-aware guidance: the radius grows by z_velocity times "
          "the velocity std across the line of sight times the time to the "
          "closest approach (DAIDALUS: 0.5-1); needs a moving-state "
          "estimator. 0 = off.",
          OnRequest(SearchLinear(0.0, 2.0))},
         z_velocity);
  EnumMember(v, "priority", kGuidancePriorityNames,
             "Which critical object first: closest_approach (the one whose "
             "closest approach comes first, the paper) or sphere_entry (the "
             "one whose safety sphere, inflated when z_position or z_velocity "
             "is on, the relative path enters first).",
             priority);
  v.Real({"prerun_weave_acceleration", Closed(0.0, 100.0), "m/s^2",
          "An observability manoeuvre during the pre-run: the UAV weaves "
          "across its path with a_y = A cos(2 pi t / prerun_weave_period), "
          "back on its course and path after each whole period, so that its "
          "bearings can fix a moving object's range (a UAV at constant "
          "velocity cannot); clipped to uav.acceleration_limit. 0 = the "
          "paper's straight pre-run.",
          OnRequest(SearchLinear(0.0, 20.0))},
         prerun_weave_acceleration);
  v.Real({"prerun_weave_period", Positive(), "s",
          "Period T of the pre-run weave (a whole number of periods in "
          "track.prerun_duration ends it on the original course and path).",
          OnRequest(SearchLinear(2.0, 20.0))},
         prerun_weave_period);
}

namespace {

// Unit vector along the part of `dir` perpendicular to r; zero when `dir` is
// (nearly) parallel to r or zero.
Eigen::Vector3d PerpendicularDirection(const Eigen::Vector3d& r,
                                       const Eigen::Vector3d& dir) {
  const Eigen::Vector3d p = dir - (r.dot(dir) / r.squaredNorm()) * r;
  const double n = p.norm();
  if (!(n > 1e-9 * dir.norm())) return Eigen::Vector3d::Zero();
  return p / n;
}

// A deterministic unit vector perpendicular to r.
Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& r) {
  Eigen::Index i = 0;
  r.cwiseAbs().minCoeff(&i);
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(i);
  return r.cross(axis).normalized();
}

// UAV -> tangent point on the side n (unit, perpendicular to r) of the
// circle of radius d around r, R > d. Centre -> tangent point is
// u = -(d/R^2) r + (sqrt(R^2 - d^2)/R) n, the docs/NOTES.md §2 u1 with c V_perp
// replaced by its direction n.
Eigen::Vector3d TangentOnSide(const Eigen::Vector3d& r, double d,
                              const Eigen::Vector3d& n) {
  const double R2 = r.squaredNorm();
  const Eigen::Vector3d u = -(d / R2) * r + std::sqrt((R2 - d * d) / R2) * n;
  return r + d * u;
}

// True when the line of sight `los` lies inside the cone of half-angle
// asin(d/R) around r (always, for R <= d).
bool InsideCone(const Eigen::Vector3d& los, const Eigen::Vector3d& r,
                double d) {
  const double R = r.norm();
  if (R <= d) return true;
  const double angle = std::atan2(los.cross(r).norm(), los.dot(r));
  return angle <= std::asin(d / R);
}

// Whether guidance steers on `ob`'s velocity: a moving belief with the
// option on.
bool Moves(const GuidanceOptions& options, const ObstacleBelief& ob) {
  return options.relative_velocity && !ob.velocity.isZero();
}

// The UAV's velocity relative to `ob` (V itself for a still belief).
Eigen::Vector3d RelativeVelocity(const GuidanceOptions& options,
                                 const Eigen::Vector3d& V,
                                 const ObstacleBelief& ob) {
  return Moves(options, ob) ? Eigen::Vector3d(V - ob.velocity) : V;
}

// The direction whose cone test releases the latch: the line of sight to
// the destination, or for a moving belief the relative velocity of the
// UAV flying along it at its forward speed u (the line of sight itself
// when the destination is not ahead).
Eigen::Vector3d DestinationDirection(const GuidanceOptions& options,
                                     const Eigen::Vector3d& los,
                                     const Eigen::Vector3d& V,
                                     const ObstacleBelief& ob) {
  if (!Moves(options, ob) || !(los.x() > 0.0)) return los;
  return (V.x() / los.x()) * los - ob.velocity;
}

}  // namespace

double Guidance::SafetyRadius(const ObstacleBelief& ob,
                              const Eigen::Vector3d& r,
                              const Eigen::Vector3d& Vr) const {
  const double d = options_.radius_margin > 0.0
                       ? ob.safety_radius * (1.0 + options_.radius_margin)
                       : ob.safety_radius;
  if (!(options_.z_position > 0.0) && !(options_.z_velocity > 0.0)) return d;
  const double V2 = Vr.squaredNorm();
  const double t_closest = V2 > 0.0 ? std::max(0.0, r.dot(Vr) / V2) : 0.0;
  return InflatedSafetyRadius(d, r, ob.position_covariance,
                              ob.velocity_covariance, t_closest,
                              options_.z_position, options_.z_velocity);
}

Guidance::Guidance(const GuidanceOptions& options) : options_(options) {
  Reset(0);
}

void Guidance::Reset(int obstacle_count) {
  previous_side_.assign(obstacle_count, 0);
  previous_normal_.assign(obstacle_count, Eigen::Vector3d::Zero());
  latched_obstacle_ = -1;
  latched_side_ = 0;
  latched_normal_.setZero();
}

GuidanceDecision Guidance::Step(const UavState& uav,
                                std::span<const ObstacleBelief> obstacles,
                                const Eigen::Vector3d& destination) {
  const int count = static_cast<int>(obstacles.size());
  if (count != static_cast<int>(previous_side_.size())) Reset(count);

  const Eigen::Vector3d& X = uav.position;
  const Eigen::Vector3d& V = uav.velocity;
  const Eigen::Vector3d los = destination - X;
  GuidanceDecision out;

  // Which obstacle to avoid: the latched one while the latch holds, else the
  // critical one with the smallest time to closest approach.
  int chosen = -1;
  CollisionCone cone;
  if (options_.latch && latched_obstacle_ >= 0 && latched_obstacle_ < count) {
    const ObstacleBelief& ob = obstacles[latched_obstacle_];
    const Eigen::Vector3d r = ob.position - X;
    const Eigen::Vector3d Vr = RelativeVelocity(options_, V, ob);
    const double d = SafetyRadius(ob, r, Vr);
    if (r.dot(Vr) > 0.0 &&
        InsideCone(DestinationDirection(options_, los, V, ob), r, d)) {
      chosen = latched_obstacle_;
      cone = ComputeCollisionCone(r, Vr, d);
    }
  }
  if (chosen < 0) {
    latched_obstacle_ = -1;
    double best_t = std::numeric_limits<double>::infinity();
    for (int i = 0; i < count; ++i) {
      const Eigen::Vector3d r = obstacles[i].position - X;
      const Eigen::Vector3d Vr = RelativeVelocity(options_, V, obstacles[i]);
      if (r.dot(Vr) <= 0.0) continue;  // passed: never critical
      const double d = SafetyRadius(obstacles[i], r, Vr);
      const CollisionCone c = ComputeCollisionCone(r, Vr, d);
      // Invalid with r.V > 0: inside the sphere or heading straight at the
      // centre; both are critical.
      const bool critical = c.critical() || !c.valid;
      double t = c.time_to_closest_approach;
      if (options_.priority == GuidancePriority::kSphereEntry) {
        // When the relative path enters the sphere: t* less the half chord.
        const double chord2 = d * d - c.miss_distance * c.miss_distance;
        const double speed = Vr.norm();
        t = c.inside_sphere ? 0.0
                            : std::max(0.0, t - (chord2 > 0.0 && speed > 0.0
                                                     ? std::sqrt(chord2) / speed
                                                     : 0.0));
      }
      if (critical && t < best_t) {
        best_t = t;
        chosen = i;
        cone = c;
      }
    }
  }

  Eigen::Vector3d rho = los;
  if (chosen >= 0) {
    const ObstacleBelief& ob = obstacles[chosen];
    const Eigen::Vector3d r = ob.position - X;
    const double d = SafetyRadius(ob, r, RelativeVelocity(options_, V, ob));
    const bool latched = chosen == latched_obstacle_;
    const Eigen::Vector3d n_previous = PerpendicularDirection(
        r, latched ? latched_normal_ : previous_normal_[chosen]);
    const Eigen::Vector3d n_lean =
        PerpendicularDirection(r, RelativeVelocity(options_, V, ob));

    // n: unit vector perpendicular to r towards the chosen tangent.
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    int side = 0;
    if (latched && !n_previous.isZero()) {
      n = n_previous;  // the latched side, its tangent recomputed below
    } else if (cone.valid) {
      // eq 31: the tangent closest in angle to V. u1 leans the way V does.
      side = cone.a > cone.b ? 1 : 2;
      n = side == 1 ? n_lean : Eigen::Vector3d(-n_lean);
    } else if (cone.inside_sphere) {
      // Keep the previous side, else the side V leans to.
      n = !n_previous.isZero() ? n_previous : n_lean;
    } else {
      // V parallel to r: the side of the destination (in the plane of r and
      // the line of sight), else the previous side.
      n = PerpendicularDirection(r, los);
      if (n.isZero()) n = n_previous;
    }
    if (n.isZero()) n = PerpendicularDirection(r, los);
    if (n.isZero()) n = AnyPerpendicular(r);

    if (cone.inside_sphere) {
      // Escape rule (inside the estimated sphere, r.V > 0): aim a distance d
      // along n, perpendicular to r, and give the aiming vector a forward
      // component of at least max(d/4, 2 coast_distance) so the laws
      // (which need rho_x > 0) steer hard sideways rather than coast.
      rho = d * n;
      rho.x() =
          std::max(rho.x(), std::max(0.25 * d, 2.0 * options_.coast_distance));
    } else {
      rho = TangentOnSide(r, d, n);
      if (Moves(options_, ob)) {
        if (const auto lead = MovingObjectAim(rho, ob.velocity, V.x())) {
          rho = *lead;
        }
      }
    }
    // Reported side: 1 when the tangent is on V's side of r (where r1 is),
    // else 2; with V parallel to r the previous label (or 1).
    if (side == 0) {
      if (!n_lean.isZero()) {
        side = n.dot(n_lean) >= 0.0 ? 1 : 2;
      } else {
        side = previous_side_[chosen] != 0 ? previous_side_[chosen] : 1;
      }
    }
    previous_side_[chosen] = side;
    previous_normal_[chosen] = n;
    if (options_.latch) {
      latched_obstacle_ = chosen;
      latched_side_ = side;
      latched_normal_ = n;
    }
    out.critical_obstacle = chosen;
    out.safety_radius = d;
    out.side = side;
    out.cone_a = cone.a;
    out.cone_b = cone.b;
    out.aiming_point = X + rho;
  } else {
    latched_obstacle_ = -1;
    latched_side_ = 0;
    out.aiming_point = destination;
  }

  if (!(rho.x() > 0.0) || rho.x() < options_.coast_distance) {
    out.coasting = true;
    return out;
  }

  const double u = V.x();
  const double k = ScheduledGain(rho.x(), u, options_.n_g, options_.k_max);
  const Eigen::Vector2d k_vw(k, k);
  Eigen::Vector2d a_lateral;
  if (options_.law == GuidanceLawKind::kDgg) {
    a_lateral = DggCommand(V, rho, k_vw);
  } else {
    const Eigen::Vector2d k_hat = options_.ngg_gain == NggGainKind::kCorrelated
                                      ? CorrelatedNggGain(V, rho, k_vw)
                                      : UncorrelatedNggGain(V, k_vw);
    a_lateral = NggCommand(V, rho, k_hat);
  }
  out.unsaturated = {0.0, a_lateral(0), a_lateral(1)};
  out.acceleration =
      LimitAcceleration(out.unsaturated, options_.acceleration_limit);
  out.saturated = out.acceleration != out.unsaturated;
  return out;
}

}  // namespace avoidlab
