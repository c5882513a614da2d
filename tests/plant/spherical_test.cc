#include "avoidlab/plant/spherical.h"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

namespace avoidlab {
namespace {

TEST(Spherical, RoundTripCartesianSphericalCartesian) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coord(-500.0, 500.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d c(coord(rng), coord(rng), coord(rng));
    const Eigen::Vector3d back =
        SphericalToCartesian<double>(CartesianToSpherical<double>(c));
    EXPECT_NEAR((back - c).norm(), 0.0, 1e-12 * c.norm()) << c.transpose();
  }
}

TEST(Spherical, RoundTripSphericalCartesianSpherical) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> range(1.0, 1000.0);
  std::uniform_real_distribution<double> azimuth(-3.1, 3.1);
  std::uniform_real_distribution<double> elevation(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d s(range(rng), azimuth(rng), elevation(rng));
    const Eigen::Vector3d back =
        CartesianToSpherical<double>(SphericalToCartesian<double>(s));
    EXPECT_NEAR(back(0), s(0), 1e-12 * s(0));
    EXPECT_NEAR(back(1), s(1), 1e-12);
    EXPECT_NEAR(back(2), s(2), 1e-12);
  }
}

TEST(Spherical, AxesMatchEquation7) {
  const Eigen::Vector3d x =
      SphericalToCartesian<double>(Eigen::Vector3d(2.0, 0.0, 0.0));
  EXPECT_NEAR((x - Eigen::Vector3d(2, 0, 0)).norm(), 0.0, 1e-15);
  const Eigen::Vector3d y = SphericalToCartesian<double>(
      Eigen::Vector3d(2.0, std::numbers::pi / 2, 0.0));
  EXPECT_NEAR((y - Eigen::Vector3d(0, 2, 0)).norm(), 0.0, 1e-15);
  const Eigen::Vector3d z = SphericalToCartesian<double>(
      Eigen::Vector3d(2.0, 0.3, std::numbers::pi / 2));
  EXPECT_NEAR((z - Eigen::Vector3d(0, 0, 2)).norm(), 0.0, 1e-15);
}

TEST(Spherical, WrapAngleToHalfOpenInterval) {
  constexpr double kPi = std::numbers::pi;
  EXPECT_DOUBLE_EQ(WrapAngle(0.5), 0.5);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3 * kPi + 0.25), -kPi + 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-2 * kPi - 0.25), -0.25, 1e-12);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, 2 * kPi), 0.0, 1e-12);
  }
}

}  // namespace
}  // namespace avoidlab
