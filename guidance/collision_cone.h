#pragma once

// The collision cone of one obstacle (paper eq 31, Appendix 7.3, docs/NOTES.md
// §2), in the plane of r = X_ob_hat - X and V, for a safety radius d.

#include <Eigen/Core>

namespace avoidlab {

struct CollisionCone {
  // False when R <= d (inside the safety sphere) or V is parallel to r: the
  // tangents then do not follow from the formulas below.
  bool valid = false;
  bool inside_sphere = false;       // R <= d
  double c = 0.0;
  double a = 0.0;                   // V = a r1 + b r2
  double b = 0.0;
  Eigen::Vector3d u1 = Eigen::Vector3d::Zero();  // centre -> tangent point 1
  Eigen::Vector3d u2 = Eigen::Vector3d::Zero();  // centre -> tangent point 2
  Eigen::Vector3d r1 = Eigen::Vector3d::Zero();  // UAV -> tangent point 1
  Eigen::Vector3d r2 = Eigen::Vector3d::Zero();  // UAV -> tangent point 2
  // Straight-line prediction: time of closest approach t* = (r.V)/|V|^2 and
  // the miss distance |r - V t*| (t* clamped at 0 for a passed obstacle).
  double time_to_closest_approach = 0.0;
  double miss_distance = 0.0;

  // Paper: critical if a > 0 and b > 0 (V inside the cone).
  bool critical() const { return valid && a > 0.0 && b > 0.0; }
};

// r: UAV -> obstacle centre; V: UAV velocity; d: safety radius (> 0).
CollisionCone ComputeCollisionCone(const Eigen::Vector3d& r,
                                   const Eigen::Vector3d& V, double d);

}  // namespace avoidlab
