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

TEST(Camera, DetectionProbabilityFallsWithRange) {
  CameraOptions options;
  EXPECT_EQ(Camera(options).DetectionProbability(1e6), 1.0);
  options.detection_probability = 0.9;
  EXPECT_EQ(Camera(options).DetectionProbability(1e6), 0.9);
  options.detection_range_m = 200.0;
  options.detection_falloff = 4.0;
  const Camera camera(options);
  EXPECT_DOUBLE_EQ(camera.DetectionProbability(200.0), 0.45);
  EXPECT_DOUBLE_EQ(camera.DetectionProbability(400.0), 0.9 / 17.0);
  EXPECT_DOUBLE_EQ(camera.DetectionProbability(0.0), 0.9);
  double previous = 1.0;
  for (double r = 10.0; r < 1000.0; r += 10.0) {
    EXPECT_LT(camera.DetectionProbability(r), previous);
    previous = camera.DetectionProbability(r);
  }
}

// Each angle goes to the centre of its pixel, w_v / pixels wide; the
// reported std adds the rounding's q^2 / 12.
TEST(Camera, QuantisedBearingIsThePixelCentre) {
  CameraOptions options;
  options.image_pixels = 1200;  // 0.1 degree pixels across 120 degrees
  const Camera camera(options);
  const double q = camera.PixelAngle();
  EXPECT_DOUBLE_EQ(q, options.width_of_view_rad() / 1200.0);
  const Eigen::Vector3d rel(100.0, 37.0, -11.0);
  const auto b = camera.Measure(rel, Eigen::Vector2d::Zero());
  ASSERT_TRUE(b.has_value());
  const double azimuth = std::atan2(37.0, 100.0);
  const double elevation = std::atan2(-11.0, std::hypot(100.0, 37.0));
  EXPECT_LE(std::abs(b->azimuth - azimuth), 0.5 * q);
  EXPECT_LE(std::abs(b->elevation - elevation), 0.5 * q);
  EXPECT_NEAR(std::remainder(b->azimuth / q - 0.5, 1.0), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(b->elevation / q - 0.5, 1.0), 0.0, 1e-9);
  const double sigma = camera.NoiseSigma(rel.norm());
  EXPECT_DOUBLE_EQ(camera.ReportedSigma(rel.norm()),
                   std::sqrt(sigma * sigma + q * q / 12.0));
  EXPECT_EQ(Camera(CameraOptions{}).PixelAngle(), 0.0);
  EXPECT_EQ(Camera(CameraOptions{}).ReportedSigma(rel.norm()),
            Camera(CameraOptions{}).NoiseSigma(rel.norm()));
}

TEST(CameraOptions, DetectionAndPixelsAreChecked) {
  CameraOptions options;
  options.detection_probability = 1.5;
  Status s = options.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("camera.detection_probability"), std::string::npos)
      << s.reason();
  EXPECT_NE(s.reason().find("[0, 1]"), std::string::npos) << s.reason();
  options = CameraOptions{};
  options.detection_range_m = -1.0;
  s = options.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("camera.detection_range_m"), std::string::npos);
  options = CameraOptions{};
  options.image_pixels = -3;
  s = options.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("camera.image_pixels"), std::string::npos);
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
