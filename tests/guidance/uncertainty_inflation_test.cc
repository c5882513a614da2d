// Uncertainty-aware guidance: the safety radius inflated by z-scores of the
// estimate's spread across the line of sight, against hand-computed
// covariances, and the priority by the inflated sphere's entry.

#include "avoidlab/guidance/uncertainty_inflation.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "avoidlab/guidance/guidance.h"

namespace avoidlab {
namespace {

TEST(UncertaintyInflation,
     CrossRangeStdIsTheLargestSpreadAcrossTheLineOfSight) {
  const Eigen::Matrix3d P = Eigen::Vector3d(100.0, 4.0, 9.0).asDiagonal();
  // Along x the range std (10) does not count: max(2, 3).
  EXPECT_NEAR(CrossRangeStd(P, {200.0, 0.0, 0.0}), 3.0, 1e-12);
  // Along y: max(10, 3).
  EXPECT_NEAR(CrossRangeStd(P, {0.0, -50.0, 0.0}), 10.0, 1e-12);
  // Correlated across r = x: [[4, 2], [2, 1]] in (y, z) has eigenvalues 5
  // and 0.
  Eigen::Matrix3d Q = Eigen::Matrix3d::Zero();
  Q(0, 0) = 400.0;
  Q.block<2, 2>(1, 1) << 4.0, 2.0, 2.0, 1.0;
  EXPECT_NEAR(CrossRangeStd(Q, {7.0, 0.0, 0.0}), std::sqrt(5.0), 1e-12);
}

TEST(UncertaintyInflation, TheRadiusGrowsByBothTerms) {
  const Eigen::Vector3d r(200.0, 0.0, 0.0);
  const Eigen::Matrix3d P = Eigen::Vector3d(100.0, 4.0, 9.0).asDiagonal();
  const Eigen::Matrix3d Pv = Eigen::Vector3d(25.0, 1.0, 0.25).asDiagonal();
  // 20 + 1.5 * 3 = 24.5; with the velocity's 0.5 * 1 m/s * 10 s, 29.5.
  EXPECT_NEAR(InflatedSafetyRadius(20.0, r, P, Pv, 10.0, 1.5, 0.0), 24.5,
              1e-12);
  EXPECT_NEAR(InflatedSafetyRadius(20.0, r, P, Pv, 10.0, 1.5, 0.5), 29.5,
              1e-12);
  // Off, the radius is d exactly, whatever the covariances.
  EXPECT_EQ(InflatedSafetyRadius(20.0, r, 1e6 * P, 1e6 * Pv, 10.0, 0.0, 0.0),
            20.0);
}

UavState AlongX() {
  UavState uav;
  uav.velocity = {10.0, 0.0, 0.0};
  return uav;
}

TEST(UncertaintyAwareGuidance, AnUncertainNearMissBecomesCritical) {
  // The straight line passes 22 m from the estimate: outside d = 20 m, but
  // inside 20 + 1.5 * 3 m when the estimate's cross-range std is 3 m.
  ObstacleBelief ob{{200.0, 22.0, 0.0}, 20.0};
  ob.position_covariance = Eigen::Vector3d(100.0, 9.0, 4.0).asDiagonal();
  const std::array<ObstacleBelief, 1> obstacles = {ob};
  const Eigen::Vector3d destination(600.0, 0.0, 0.0);
  Guidance plain(GuidanceOptions{});
  EXPECT_EQ(plain.Step(AlongX(), obstacles, destination).critical_obstacle, -1);
  GuidanceOptions aware;
  aware.z_position = 1.5;
  Guidance g(aware);
  const GuidanceDecision out = g.Step(AlongX(), obstacles, destination);
  EXPECT_EQ(out.critical_obstacle, 0);
  // Across r = (200, 22, 0): 2 m along z, and in the horizontal plane the
  // direction (-22, 200) / |.|, whose variance mixes the range's 100 m^2:
  // (22^2 100 + 200^2 9) / (200^2 + 22^2) = 10.09 m^2, the larger.
  const double across = (22.0 * 22.0 * 100.0 + 200.0 * 200.0 * 9.0) /
                        (200.0 * 200.0 + 22.0 * 22.0);
  EXPECT_NEAR(out.safety_radius, 20.0 + 1.5 * std::sqrt(across), 1e-12);
}

TEST(UncertaintyAwareGuidance, TheMarginScalesTheRadiusBeforeTheInflation) {
  // The line passes 21 m from the obstacle: outside d = 20 m, inside
  // 1.1 d = 22 m; with z_position = 1.5 and a 2 m cross-range std the
  // radius is 1.1 * 20 + 1.5 * 2.
  ObstacleBelief ob{{200.0, 21.0, 0.0}, 20.0};
  const std::array<ObstacleBelief, 1> obstacles = {ob};
  const Eigen::Vector3d destination(600.0, 0.0, 0.0);
  Guidance plain(GuidanceOptions{});
  EXPECT_EQ(plain.Step(AlongX(), obstacles, destination).critical_obstacle, -1);
  GuidanceOptions margin;
  margin.radius_margin = 0.1;
  Guidance g(margin);
  const GuidanceDecision out = g.Step(AlongX(), obstacles, destination);
  EXPECT_EQ(out.critical_obstacle, 0);
  EXPECT_DOUBLE_EQ(out.safety_radius, 22.0);
  ObstacleBelief uncertain = ob;
  uncertain.position_covariance = Eigen::Vector3d(4.0, 4.0, 4.0).asDiagonal();
  const std::array<ObstacleBelief, 1> uncertain_obstacles = {uncertain};
  margin.z_position = 1.5;
  Guidance both(margin);
  EXPECT_NEAR(
      both.Step(AlongX(), uncertain_obstacles, destination).safety_radius,
      22.0 + 1.5 * 2.0, 1e-12);
}

TEST(UncertaintyAwareGuidance, SphereEntryPutsTheUncertainObjectFirst) {
  // A: 150 m ahead on the line, d = 20 m: closest approach in 15 s, entry
  // at 13 s. B: 160 m ahead, cross-range std 80/3 m: closest approach in
  // 16 s, but its sphere (20 + 1.5 * 80/3 = 60 m) is entered at 10 s.
  ObstacleBelief a{{150.0, 0.5, 0.0}, 20.0};
  ObstacleBelief b{{160.0, -0.5, 0.0}, 20.0};
  const double s = 80.0 / 3.0;
  b.position_covariance = Eigen::Vector3d(1.0, s * s, s * s).asDiagonal();
  const std::array<ObstacleBelief, 2> obstacles = {a, b};
  const Eigen::Vector3d destination(600.0, 0.0, 0.0);
  GuidanceOptions aware;
  aware.z_position = 1.5;
  Guidance by_approach(aware);
  EXPECT_EQ(
      by_approach.Step(AlongX(), obstacles, destination).critical_obstacle, 0);
  aware.priority = GuidancePriority::kSphereEntry;
  Guidance by_entry(aware);
  EXPECT_EQ(by_entry.Step(AlongX(), obstacles, destination).critical_obstacle,
            1);
}

}  // namespace
}  // namespace avoidlab
