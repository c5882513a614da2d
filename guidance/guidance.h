#pragma once

// One guidance step: collision cones of all obstacle beliefs, choice of the
// critical obstacle and tangent (aiming point), NGG or DGG towards it (or
// towards the destination belief when nothing is critical), saturation.
// Input is beliefs only; it never sees the truth. The decision carries the
// reasons so traces can be plotted and tested.

#include <Eigen/Core>
#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/guidance/guidance_law.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab {

enum class NggGainKind { kUncorrelated = 0, kCorrelated = 1 };
inline constexpr std::array<std::string_view, 2> kNggGainNames = {
    "uncorrelated", "correlated"};

// Which critical object is avoided first: the one whose closest approach
// comes first (the paper), or the one whose safety sphere -- inflated when
// z_position or z_velocity is on -- the relative path enters first.
enum class GuidancePriority { kClosestApproach = 0, kSphereEntry = 1 };
inline constexpr std::array<std::string_view, 2> kGuidancePriorityNames = {
    "closest_approach", "sphere_entry"};

struct GuidanceOptions {
  GuidanceLawKind law = GuidanceLawKind::kDgg;
  double n_g = 8.0;    // k = min(N_g / t_go, k_max)  (docs/NOTES.md §3)
  double k_max = 5.0;  // 1/s
  NggGainKind ngg_gain = NggGainKind::kUncorrelated;
  double acceleration_limit = 20.0;  // m/s^2 per axis (paper)
  // Keep the chosen obstacle and side until the destination line of sight
  // leaves its cone or the obstacle is passed (docs/NOTES.md §2). On by
  // default: with two obstacles and perfect knowledge, recomputing every step
  // turns towards obstacle 2 before obstacle 1 is passed (ASSUMPTIONS.md row
  // 22).
  bool latch = true;
  // Coast (zero command) when the aiming vector's x component is below this.
  double coast_distance = 1.0;  // m
  // Steer on each object's velocity belief: its collision cone is that of
  // the relative velocity and the aim leads it (moving_object_aim.h).
  // false: every object as if still (the paper). A still belief (zero
  // velocity) steers bit for bit the same either way.
  bool relative_velocity = true;
  // Each safety radius times (1 + radius_margin), before the inflation
  // below: a margin against the few per cent a discrete-time pass ends
  // inside the sphere it aims at. 0: the paper's d.
  double radius_margin = 0.0;
  // Uncertainty-aware guidance (guidance/uncertainty_inflation.h): each
  // object's safety radius grows by z_position times its position std
  // across the line of sight, and by z_velocity times its velocity std
  // across it times the time to the closest approach. 0: the paper's d.
  double z_position = 0.0;
  double z_velocity = 0.0;
  GuidancePriority priority = GuidancePriority::kClosestApproach;
  // An observability manoeuvre instead of the straight pre-run
  // (guidance/prerun_weave.h): a_y = A cos(2 pi t / T). 0: the paper's.
  double prerun_weave_acceleration = 0.0;  // A [m/s^2]
  double prerun_weave_period = 10.0;       // T [s]

  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "guidance"); }
};

struct ObstacleBelief {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double safety_radius = 0.0;
  // Inertial velocity [m/s]; zero for a still object or a still-object
  // estimate.
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  // The estimate's covariances (zero for the truth, and the velocity's for
  // a still-object estimate); read only when z_position or z_velocity is on.
  Eigen::Matrix3d position_covariance = Eigen::Matrix3d::Zero();  // [m^2]
  Eigen::Matrix3d velocity_covariance = Eigen::Matrix3d::Zero();  // [m^2/s^2]
};

struct GuidanceDecision {
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // saturated, a_x=0
  Eigen::Vector3d unsaturated = Eigen::Vector3d::Zero();
  Eigen::Vector3d aiming_point = Eigen::Vector3d::Zero();  // X_ap in F_I
  int critical_obstacle = -1;  // index into the beliefs, -1: none
  double safety_radius = 0.0;  // the chosen object's, inflated or not [m]
  int side = 0;                // 1: r1, 2: r2, 0: destination
  double cone_a = 0.0;         // a, b of the chosen obstacle's cone
  double cone_b = 0.0;
  bool coasting = false;
  bool saturated = false;
};

class Guidance {
 public:
  explicit Guidance(const GuidanceOptions& options);

  // Forgets latched choices and previous sides (start of an episode).
  void Reset(int obstacle_count);

  GuidanceDecision Step(const UavState& uav,
                        std::span<const ObstacleBelief> obstacles,
                        const Eigen::Vector3d& destination);

 private:
  // The radius object `ob` is avoided with (z-inflated when on), r = its
  // position - X, Vr the relative velocity.
  double SafetyRadius(const ObstacleBelief& ob, const Eigen::Vector3d& r,
                      const Eigen::Vector3d& Vr) const;

  GuidanceOptions options_;
  std::vector<int> previous_side_;  // per obstacle, for degenerate cases
  // Per obstacle: unit vector perpendicular to r pointing to the tangent
  // chosen last (zero: none yet). Side labels 1/2 follow V (u1 leans the way
  // V does), so the physical side must be kept as a direction.
  std::vector<Eigen::Vector3d> previous_normal_;
  int latched_obstacle_ = -1;
  int latched_side_ = 0;
  Eigen::Vector3d latched_normal_ = Eigen::Vector3d::Zero();
};

}  // namespace avoidlab
