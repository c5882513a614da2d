#include "avoidlab/plant/camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace avoidlab {
namespace {

TEST(BearingNoise, MatchesEquation16And17) {
  const double wv = 120.0 * std::numbers::pi / 180.0;
  // r = 0: no noise; large r: m -> m0, sigma -> m0 w_v / 300.
  EXPECT_DOUBLE_EQ(BearingNoiseSigma(0.0, 20.0, 0.99, wv), 0.0);
  EXPECT_NEAR(BearingNoiseSigma(1e5, 20.0, 0.99, wv), 20.0 * wv / 300.0, 1e-12);
  const double r = 100.0;
  const double m = 20.0 * (1.0 - std::pow(0.99, r));
  EXPECT_DOUBLE_EQ(BearingNoiseSigma(r, 20.0, 0.99, wv), m * wv / 100.0 / 3.0);
  // Monotone in range.
  double previous = 0.0;
  for (double range = 1.0; range < 600.0; range += 10.0) {
    const double sigma = BearingNoiseSigma(range, 20.0, 0.99, wv);
    EXPECT_GT(sigma, previous);
    previous = sigma;
  }
}

TEST(Camera, NoiseFreeBearingIsExact) {
  Camera camera(CameraOptions{});
  const Eigen::Vector3d rel(100.0, 50.0, -20.0);
  const auto b = camera.Measure(rel, Eigen::Vector2d::Zero());
  ASSERT_TRUE(b.has_value());
  EXPECT_DOUBLE_EQ(b->azimuth, std::atan2(50.0, 100.0));
  EXPECT_DOUBLE_EQ(b->elevation, std::atan2(-20.0, std::hypot(100.0, 50.0)));
}

TEST(Camera, NoiseScalesWithSigmaOfTrueRange) {
  Camera camera(CameraOptions{});
  const Eigen::Vector3d rel(300.0, 0.0, 0.0);
  const auto b = camera.Measure(rel, Eigen::Vector2d(1.0, -2.0));
  ASSERT_TRUE(b.has_value());
  const double sigma = camera.NoiseSigma(300.0);
  EXPECT_NEAR(b->azimuth, sigma, 1e-15);
  EXPECT_NEAR(b->elevation, -2.0 * sigma, 1e-15);
}

TEST(Camera, FieldOfViewGate) {
  CameraOptions options;
  options.field_of_view_gate = true;
  Camera camera(options);
  EXPECT_TRUE(camera.Measure({100, 0, 0}, {0, 0}).has_value());
  // 70 degrees off the x axis is outside +-60.
  const double a = 70.0 * std::numbers::pi / 180.0;
  EXPECT_FALSE(
      camera.Measure({std::cos(a), std::sin(a), 0.0}, {0, 0}).has_value());
  EXPECT_FALSE(
      camera.Measure({std::cos(a), 0.0, std::sin(a)}, {0, 0}).has_value());
  options.field_of_view_gate = false;
  EXPECT_TRUE(Camera(options)
                  .Measure({std::cos(a), std::sin(a), 0.0}, {0, 0})
                  .has_value());
}

TEST(CameraOptions, ValidationNamesKeyAndRange) {
  CameraOptions options;
  options.delta = 1.5;
  const Status s = options.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("camera.delta"), std::string::npos) << s.reason();
  EXPECT_NE(s.reason().find("(0, 1)"), std::string::npos) << s.reason();
  options.delta = std::nan("");
  EXPECT_NE(options.Validate().reason().find("NaN"), std::string::npos);
}

}  // namespace
}  // namespace avoidlab
