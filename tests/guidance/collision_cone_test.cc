#include "avoidlab/guidance/collision_cone.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace avoidlab {
namespace {

Eigen::Vector3d RandomUnit(std::mt19937& gen) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d x;
  do {
    x = {normal(gen), normal(gen), normal(gen)};
  } while (x.norm() < 1e-3);
  return x.normalized();
}

// Unit vector at angle `angle` from the unit vector e, in a random direction.
Eigen::Vector3d TiltedFrom(const Eigen::Vector3d& e, double angle,
                           std::mt19937& gen) {
  Eigen::Vector3d p = RandomUnit(gen);
  p = (p - p.dot(e) * e).normalized();
  return std::cos(angle) * e + std::sin(angle) * p;
}

struct Encounter {
  Eigen::Vector3d r;
  Eigen::Vector3d V;
  double d;
};

// R in (d, 50 d]; half of the draws put V within twice the cone half-angle
// of r so that critical and non-critical cases both occur often.
Encounter RandomEncounter(std::mt19937& gen, int i) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  Encounter e;
  e.d = 1.0 + 49.0 * uniform(gen);
  const double R = e.d * (1.001 + 49.0 * uniform(gen));
  e.r = R * RandomUnit(gen);
  const double speed = 1.0 + 29.0 * uniform(gen);
  if (i % 2 == 0) {
    const double half_angle = std::asin(e.d / R);
    e.V = speed *
          TiltedFrom(e.r.normalized(), 2.0 * half_angle * uniform(gen), gen);
  } else {
    e.V = speed * RandomUnit(gen);
  }
  return e;
}

constexpr int kDraws = 20000;

TEST(CollisionCone, VelocityIsCombinationOfTangents) {
  std::mt19937 gen(1);
  for (int i = 0; i < kDraws; ++i) {
    const Encounter e = RandomEncounter(gen, i);
    const CollisionCone cone = ComputeCollisionCone(e.r, e.V, e.d);
    ASSERT_TRUE(cone.valid);
    const Eigen::Vector3d V_rebuilt = cone.a * cone.r1 + cone.b * cone.r2;
    EXPECT_LE((V_rebuilt - e.V).norm(), 1e-9 * e.V.norm()) << "draw " << i;
  }
}

TEST(CollisionCone, TangentsHaveTheRightLengthsAndAreTangent) {
  std::mt19937 gen(2);
  for (int i = 0; i < kDraws; ++i) {
    const Encounter e = RandomEncounter(gen, i);
    const CollisionCone cone = ComputeCollisionCone(e.r, e.V, e.d);
    ASSERT_TRUE(cone.valid);
    const double R = e.r.norm();
    const double tangent_length = std::sqrt(R * R - e.d * e.d);
    EXPECT_NEAR(cone.r1.norm(), tangent_length, 1e-9 * R) << "draw " << i;
    EXPECT_NEAR(cone.r2.norm(), tangent_length, 1e-9 * R) << "draw " << i;
    EXPECT_NEAR(cone.u1.norm(), 1.0, 1e-9) << "draw " << i;
    EXPECT_NEAR(cone.u2.norm(), 1.0, 1e-9) << "draw " << i;
    // The tangent line is perpendicular to the radius at the tangent point.
    EXPECT_NEAR(cone.r1.dot(cone.u1), 0.0, 1e-9 * R) << "draw " << i;
    EXPECT_NEAR(cone.r2.dot(cone.u2), 0.0, 1e-9 * R) << "draw " << i;
    // Tangent points lie on the safety sphere, in the plane of r and V.
    EXPECT_NEAR((cone.r1 - e.r).norm(), e.d, 1e-9 * R);
    EXPECT_NEAR((cone.r2 - e.r).norm(), e.d, 1e-9 * R);
    const Eigen::Vector3d normal = e.r.cross(e.V).normalized();
    EXPECT_NEAR(cone.r1.dot(normal), 0.0, 1e-9 * R);
    EXPECT_NEAR(cone.r2.dot(normal), 0.0, 1e-9 * R);
    // The two tangents are distinct and symmetric about r.
    EXPECT_NEAR(cone.r1.dot(e.r), cone.r2.dot(e.r), 1e-9 * R * R);
  }
}

TEST(CollisionCone, CriticalIffStraightLineMissIsBelowSafetyRadius) {
  std::mt19937 gen(3);
  int critical = 0;
  int safe = 0;
  for (int i = 0; i < kDraws; ++i) {
    const Encounter e = RandomEncounter(gen, i);
    const CollisionCone cone = ComputeCollisionCone(e.r, e.V, e.d);
    // Independent straight-line prediction.
    const double t_star = e.r.dot(e.V) / e.V.squaredNorm();
    const double miss =
        t_star > 0.0 ? e.r.cross(e.V).norm() / e.V.norm() : e.r.norm();
    EXPECT_NEAR(cone.time_to_closest_approach, std::max(0.0, t_star),
                1e-9 * (1.0 + std::abs(t_star)));
    EXPECT_NEAR(cone.miss_distance, miss, 1e-9 * e.r.norm());
    if (std::abs(miss - e.d) < 1e-6 * e.d) continue;
    const bool expected = t_star > 0.0 && miss < e.d;
    EXPECT_EQ(cone.critical(), expected)
        << "draw " << i << " miss/d " << miss / e.d << " t* " << t_star;
    // Equivalently: the angle between V and r is below asin(d/R).
    const double angle = std::atan2(e.r.cross(e.V).norm(), e.r.dot(e.V));
    EXPECT_EQ(cone.critical(), angle < std::asin(e.d / e.r.norm()));
    (expected ? critical : safe) += 1;
  }
  // Both outcomes were exercised.
  EXPECT_GT(critical, kDraws / 10);
  EXPECT_GT(safe, kDraws / 10);
}

TEST(CollisionCone, PassedObstacleIsNeverCritical) {
  std::mt19937 gen(4);
  for (int i = 0; i < kDraws; ++i) {
    Encounter e = RandomEncounter(gen, i);
    if (e.r.dot(e.V) > 0.0) e.V = -e.V;  // obstacle behind
    const CollisionCone cone = ComputeCollisionCone(e.r, e.V, e.d);
    EXPECT_FALSE(cone.critical()) << "draw " << i;
    EXPECT_EQ(cone.time_to_closest_approach, 0.0);
    EXPECT_NEAR(cone.miss_distance, e.r.norm(), 1e-12 * e.r.norm());
  }
}

TEST(CollisionCone, LargerCoefficientMarksTheTangentClosestInAngleToV) {
  std::mt19937 gen(5);
  auto angle = [](const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
    return std::atan2(x.cross(y).norm(), x.dot(y));
  };
  for (int i = 0; i < kDraws; ++i) {
    const Encounter e = RandomEncounter(gen, i);
    const CollisionCone cone = ComputeCollisionCone(e.r, e.V, e.d);
    ASSERT_TRUE(cone.valid);
    const double angle1 = angle(cone.r1, e.V);
    const double angle2 = angle(cone.r2, e.V);
    if (std::abs(angle1 - angle2) < 1e-9) continue;
    const Eigen::Vector3d& aim = cone.a > cone.b ? cone.r1 : cone.r2;
    EXPECT_LE(angle(aim, e.V), std::min(angle1, angle2) + 1e-12)
        << "draw " << i;
    // u1 leans the way V does (side 1 is V's side of r).
    EXPECT_GT(cone.a, cone.b);
  }
}

TEST(CollisionCone, InsideTheSphereIsFlaggedAndStillPredicts) {
  const Eigen::Vector3d r(5.0, 1.0, 0.0);
  const Eigen::Vector3d V(10.0, 0.0, 0.0);
  const CollisionCone cone = ComputeCollisionCone(r, V, 20.0);
  EXPECT_FALSE(cone.valid);
  EXPECT_TRUE(cone.inside_sphere);
  EXPECT_FALSE(cone.critical());
  EXPECT_DOUBLE_EQ(cone.time_to_closest_approach, 0.5);
  EXPECT_DOUBLE_EQ(cone.miss_distance, 1.0);
  // Exactly on the sphere counts as inside.
  EXPECT_TRUE(ComputeCollisionCone({20.0, 0.0, 0.0}, V, 20.0).inside_sphere);
}

TEST(CollisionCone, VelocityParallelToRIsDegenerate) {
  const Eigen::Vector3d r(100.0, 50.0, -20.0);
  for (double scale : {1e-3, 1.0, 7.0}) {
    const CollisionCone cone = ComputeCollisionCone(r, scale * r, 10.0);
    EXPECT_FALSE(cone.valid);
    EXPECT_FALSE(cone.inside_sphere);
    EXPECT_FALSE(cone.critical());
    EXPECT_NEAR(cone.time_to_closest_approach, 1.0 / scale, 1e-9 / scale);
    EXPECT_NEAR(cone.miss_distance, 0.0, 1e-9);
  }
  // Barely off parallel is still valid and consistent.
  const Eigen::Vector3d V = r + Eigen::Vector3d(0.0, 0.0, 1e-3);
  const CollisionCone cone = ComputeCollisionCone(r, V, 10.0);
  ASSERT_TRUE(cone.valid);
  EXPECT_TRUE(cone.critical());
  EXPECT_LE((cone.a * cone.r1 + cone.b * cone.r2 - V).norm(), 1e-6 * V.norm());
  // Zero velocity: no cone, nothing predicted.
  const CollisionCone still =
      ComputeCollisionCone(r, Eigen::Vector3d::Zero(), 10.0);
  EXPECT_FALSE(still.valid);
  EXPECT_EQ(still.time_to_closest_approach, 0.0);
  EXPECT_DOUBLE_EQ(still.miss_distance, r.norm());
}

}  // namespace
}  // namespace avoidlab
