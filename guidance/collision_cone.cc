#include "avoidlab/guidance/collision_cone.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace avoidlab {

namespace {

// V counts as parallel to r when sin^2 of the angle between them is below
// this: the tangents (c -> inf) then lose all precision.
constexpr double kParallelSin2 = 1e-12;

}  // namespace

CollisionCone ComputeCollisionCone(const Eigen::Vector3d& r,
                                   const Eigen::Vector3d& V, double d) {
  CollisionCone cone;
  const double R2 = r.squaredNorm();
  const double V2 = V.squaredNorm();
  const double rV = r.dot(V);

  // Straight-line prediction (docs/NOTES.md §2), clamped at 0 for a passed
  // obstacle.
  cone.time_to_closest_approach = V2 > 0.0 ? std::max(0.0, rV / V2) : 0.0;
  cone.miss_distance = (r - V * cone.time_to_closest_approach).norm();

  if (R2 <= d * d) {
    cone.inside_sphere = true;
    return cone;
  }
  // R^2 |V|^2 - (r.V)^2 = |r x V|^2 (Lagrange identity); the cross product
  // keeps its precision when V is nearly parallel to r.
  const double cross2 = r.cross(V).squaredNorm();
  if (!(cross2 > kParallelSin2 * R2 * V2)) return cone;

  // eq 31 / docs/NOTES.md §2.
  const double R2_minus_d2 = R2 - d * d;
  const double c = std::sqrt(R2_minus_d2 / cross2);
  cone.c = c;
  cone.u1 = -((c * rV + d) / R2) * r + c * V;
  cone.u2 = ((c * rV - d) / R2) * r - c * V;
  cone.r1 = r + d * cone.u1;
  cone.r2 = r + d * cone.u2;
  cone.a = 0.5 * (rV / R2_minus_d2 + 1.0 / (c * d));
  cone.b = 0.5 * (rV / R2_minus_d2 - 1.0 / (c * d));
  cone.valid = true;
  return cone;
}

}  // namespace avoidlab
