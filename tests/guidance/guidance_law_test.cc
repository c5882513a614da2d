#include "avoidlab/guidance/guidance_law.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace avoidlab {
namespace {

struct Draw {
  Eigen::Vector3d V;
  Eigen::Vector3d rho;  // rho_x > 0
  Eigen::Vector2d lateral_star;
  Eigen::Vector2d k;
};

// u in [5, 20], v, w in [-10, 10], v*, w* in [-20, 20], k in [0.05, 1]: the
// DGG commands are of order 1-20 m/s^2.
Draw RandomDraw(std::mt19937& gen) {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  auto between = [&](double lo, double hi) {
    return lo + (hi - lo) * uniform(gen);
  };
  Draw s;
  s.V = {between(5.0, 20.0), between(-10.0, 10.0), between(-10.0, 10.0)};
  s.lateral_star = {between(-20.0, 20.0), between(-20.0, 20.0)};
  const double rho_x = between(1.0, 600.0);
  s.rho = {rho_x, rho_x * s.lateral_star(0) / s.V.x(),
           rho_x * s.lateral_star(1) / s.V.x()};
  s.k = {between(0.05, 1.0), between(0.05, 1.0)};
  return s;
}

TEST(GuidanceLaw, DesiredLateralVelocityUsesTheRelativeAimingVector) {
  const Eigen::Vector3d V(10.0, 2.0, -1.0);
  const Eigen::Vector3d rho(100.0, 30.0, -50.0);
  const Eigen::Vector2d star = DesiredLateralVelocity(V, rho);
  EXPECT_DOUBLE_EQ(star(0), 3.0);   // u rho_y / rho_x
  EXPECT_DOUBLE_EQ(star(1), -5.0);  // u rho_z / rho_x
}

TEST(GuidanceLaw, DggIsEq33WithTheStableSign) {
  std::mt19937 gen(11);
  for (int i = 0; i < 1000; ++i) {
    const Draw s = RandomDraw(gen);
    const Eigen::Vector2d star = DesiredLateralVelocity(s.V, s.rho);
    const Eigen::Vector2d a = DggCommand(s.V, s.rho, s.k);
    EXPECT_NEAR(a(0), -s.k(0) * (s.V.y() - star(0)), 1e-12);
    EXPECT_NEAR(a(1), -s.k(1) * (s.V.z() - star(1)), 1e-12);
    // The command drives v towards v* (docs/NOTES.md §1.1).
    EXPECT_LE(a(0) * (s.V.y() - star(0)), 0.0);
    EXPECT_LE(a(1) * (s.V.z() - star(1)), 0.0);
  }
}

TEST(GuidanceLaw, AngleSignAndSineFollowNotes12) {
  std::mt19937 gen(12);
  for (int i = 0; i < 10000; ++i) {
    const Draw s = RandomDraw(gen);
    const double u = s.V.x();
    const double v = s.V.y();
    const double w = s.V.z();
    const Eigen::Vector2d star = DesiredLateralVelocity(s.V, s.rho);
    const Eigen::Vector2d theta = AimingAngles(s.V, s.rho);
    const Eigen::Vector2d a = DggCommand(s.V, s.rho, s.k);
    const double v_star = star(0);
    const double w_star = star(1);
    EXPECT_NEAR(
        std::sin(theta(0)),
        u * (v_star - v) /
            (std::sqrt(u * u + v * v) * std::sqrt(u * u + v_star * v_star)),
        1e-12);
    EXPECT_NEAR(
        std::sin(theta(1)),
        u * (w_star - w) /
            (std::sqrt(u * u + w * w) * std::sqrt(u * u + w_star * w_star)),
        1e-12);
    if (v_star < v) {
      EXPECT_LT(a(0), 0.0);
      EXPECT_LT(theta(0), 0.0);
    } else if (v_star > v) {
      EXPECT_GT(a(0), 0.0);
      EXPECT_GT(theta(0), 0.0);
    }
    if (w_star < w) {
      EXPECT_LT(a(1), 0.0);
      EXPECT_LT(theta(1), 0.0);
    } else if (w_star > w) {
      EXPECT_GT(a(1), 0.0);
      EXPECT_GT(theta(1), 0.0);
    }
  }
}

TEST(GuidanceLaw, AimingAngleIsTheSignedAngleFromVToRho) {
  // V along x, rho 45 degrees to +y and -z.
  const Eigen::Vector3d V(10.0, 0.0, 0.0);
  const Eigen::Vector3d rho(50.0, 50.0, -50.0);
  const Eigen::Vector2d theta = AimingAngles(V, rho);
  EXPECT_NEAR(theta(0), std::numbers::pi / 4, 1e-15);
  EXPECT_NEAR(theta(1), -std::numbers::pi / 4, 1e-15);
}

TEST(GuidanceLaw, NggEqualsDggWithTheCorrelatedGain) {
  std::mt19937 gen(13);
  double largest = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const Draw s = RandomDraw(gen);
    const Eigen::Vector2d dgg = DggCommand(s.V, s.rho, s.k);
    const Eigen::Vector2d k_hat = CorrelatedNggGain(s.V, s.rho, s.k);
    const Eigen::Vector2d ngg = NggCommand(s.V, s.rho, k_hat);
    EXPECT_NEAR(ngg(0), dgg(0), 1e-12) << "draw " << i;
    EXPECT_NEAR(ngg(1), dgg(1), 1e-12) << "draw " << i;
    largest = std::max(largest, dgg.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest, 10.0);  // the draws reach the interesting scale
}

TEST(GuidanceLaw, CorrelatedGainSatisfiesEq34And35) {
  std::mt19937 gen(14);
  for (int i = 0; i < 1000; ++i) {
    const Draw s = RandomDraw(gen);
    const double u = s.V.x();
    const Eigen::Vector2d k_hat = CorrelatedNggGain(s.V, s.rho, s.k);
    const Eigen::Vector2d star = DesiredLateralVelocity(s.V, s.rho);
    const double k_v = k_hat(0) * u /
                       (std::sqrt(u * u + s.V.y() * s.V.y()) *
                        std::sqrt(u * u + star(0) * star(0)));
    const double k_w = k_hat(1) * u /
                       (std::sqrt(u * u + s.V.z() * s.V.z()) *
                        std::sqrt(u * u + star(1) * star(1)));
    EXPECT_NEAR(k_v, s.k(0), 1e-14);
    EXPECT_NEAR(k_w, s.k(1), 1e-14);
  }
}

TEST(GuidanceLaw, UncorrelatedGainScalesWithPlaneSpeed) {
  const Eigen::Vector3d V(3.0, 4.0, 0.0);
  const Eigen::Vector2d k_hat = UncorrelatedNggGain(V, {2.0, 0.5});
  EXPECT_DOUBLE_EQ(k_hat(0), 2.0 * 5.0);
  EXPECT_DOUBLE_EQ(k_hat(1), 0.5 * 3.0);
}

TEST(GuidanceLaw, ScheduledGainIsNgOverTgoCapped) {
  // t_go = 200 / 10 = 20 s: k = 8 / 20.
  EXPECT_DOUBLE_EQ(ScheduledGain(200.0, 10.0, 8.0, 5.0), 0.4);
  // t_go = 1 s: 8 / 1 capped at 5.
  EXPECT_DOUBLE_EQ(ScheduledGain(10.0, 10.0, 8.0, 5.0), 5.0);
  // Exactly at the cap.
  EXPECT_DOUBLE_EQ(ScheduledGain(16.0, 10.0, 8.0, 5.0), 5.0);
  // t_go <= 0 (aiming point behind, or u <= 0): k_max.
  EXPECT_DOUBLE_EQ(ScheduledGain(0.0, 10.0, 8.0, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(ScheduledGain(-3.0, 10.0, 8.0, 5.0), 5.0);
  EXPECT_DOUBLE_EQ(ScheduledGain(100.0, -10.0, 8.0, 5.0), 5.0);
  // Monotone in t_go.
  double previous = ScheduledGain(1.0, 10.0, 8.0, 5.0);
  for (double rho_x = 2.0; rho_x < 1000.0; rho_x *= 1.5) {
    const double k = ScheduledGain(rho_x, 10.0, 8.0, 5.0);
    EXPECT_LE(k, previous);
    // Below the cap k t_go = N_g, so k > 1/t_go for N_g > 1 (docs/NOTES.md §3).
    if (k < 5.0) {
      EXPECT_DOUBLE_EQ(k * rho_x / 10.0, 8.0);
    }
    previous = k;
  }
}

}  // namespace
}  // namespace avoidlab
