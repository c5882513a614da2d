// The simulated camera's missed detections: a rate that matches P_D, draws
// of their own (the bearings that are seen are the ideal camera's bit for
// bit), and a destination that is always seen.

#include "avoidlab/episode/simulated_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/scenario.h"

namespace avoidlab {
namespace {

TEST(SimulatedCamera, MissesAtTheDetectionRateWithItsOwnDraws) {
  const Config config;
  const RandomStreams streams(7, 3);
  const Scenario scenario = DrawScenario(config.scenario, streams);
  ASSERT_EQ(scenario.object_count(), 2);  // one obstacle, the destination
  CameraOptions missing = config.camera;
  missing.detection_probability = 0.7;
  const SimulatedCamera ideal(scenario, config.camera, streams, 1);
  const SimulatedCamera camera(scenario, missing, streams, 1);
  std::vector<std::optional<Sighting>> a(2), b(2);
  const int frames = 20000;
  int seen = 0;
  for (long long k = 0; k < frames; ++k) {
    ASSERT_TRUE(ideal.Measure(k, scenario.uav, a));
    ASSERT_TRUE(camera.Measure(k, scenario.uav, b));
    ASSERT_TRUE(a[0].has_value());
    ASSERT_TRUE(b[1].has_value()) << "the destination is always seen";
    EXPECT_EQ(b[1]->bearing.azimuth, a[1]->bearing.azimuth);
    if (!b[0]) continue;
    ++seen;
    EXPECT_EQ(b[0]->bearing.azimuth, a[0]->bearing.azimuth);
    EXPECT_EQ(b[0]->bearing.elevation, a[0]->bearing.elevation);
    EXPECT_EQ(b[0]->sigma, a[0]->sigma);
  }
  // Binomial(20000, 0.7): std 64.8 frames; 5 std either side.
  const double expected = 0.7 * frames;
  const double sd = std::sqrt(frames * 0.7 * 0.3);
  EXPECT_NEAR(seen, expected, 5.0 * sd);
}

TEST(SimulatedCamera, NeverDetectedWithZeroProbability) {
  Config config;
  config.camera.detection_probability = 0.0;
  const RandomStreams streams(1, 0);
  const Scenario scenario = DrawScenario(config.scenario, streams);
  const SimulatedCamera camera(scenario, config.camera, streams, 1);
  std::vector<std::optional<Sighting>> out(2);
  for (long long k = 0; k < 500; ++k) {
    ASSERT_TRUE(camera.Measure(k, scenario.uav, out));
    EXPECT_FALSE(out[0].has_value());
    EXPECT_TRUE(out[1].has_value());
  }
}

}  // namespace
}  // namespace avoidlab
