// The camera's false alarms (camera.false_alarm_rate): a Poisson count per
// frame, uniform over the field of view, from a stream of their own (the
// objects' bearings are the ideal camera's bit for bit).

#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/simulated_camera.h"
#include "avoidlab/plant/random_streams.h"
#include "avoidlab/plant/scenario.h"

namespace avoidlab {
namespace {

TEST(Clutter, CountIsPoissonAndUniformInTheView) {
  Config config;
  config.camera.false_alarm_rate = 1.5;
  const RandomStreams streams(3, 11);
  const Scenario scenario = DrawScenario(config.scenario, streams);
  const SimulatedCamera camera(scenario, config.camera, streams, 1);
  const int capacity = Camera(config.camera).ClutterCapacity();
  ASSERT_GE(capacity, 20);
  std::vector<std::optional<Sighting>> out(
      static_cast<std::size_t>(scenario.object_count() + capacity));
  const int frames = 20000;
  const double half = 0.5 * config.camera.width_of_view_rad();
  double sum = 0.0, sum2 = 0.0, azimuth_sum = 0.0;
  int empty = 0, right = 0, total = 0;
  for (long long k = 0; k < frames; ++k) {
    ASSERT_TRUE(camera.Measure(k, scenario.uav, out));
    int count = 0;
    for (std::size_t i = static_cast<std::size_t>(scenario.object_count());
         i < out.size(); ++i) {
      if (!out[i]) continue;
      ++count;
      const Bearing& b = out[i]->bearing;
      EXPECT_LE(std::abs(b.azimuth), half);
      EXPECT_LE(std::abs(b.elevation), half);
      EXPECT_TRUE(std::isnan(out[i]->sigma)) << "a false alarm has no sigma";
      azimuth_sum += b.azimuth;
      right += b.azimuth > 0.0;
    }
    sum += count;
    sum2 += count * count;
    empty += count == 0;
    total += count;
  }
  // Poisson(1.5): mean 1.5 (std of the mean sqrt(1.5 / 20000) = 0.0087),
  // variance 1.5, P(0) = e^-1.5 = 0.2231 (binomial std 0.0029); 5 std.
  const double mean = sum / frames;
  const double variance = sum2 / frames - mean * mean;
  EXPECT_NEAR(mean, 1.5, 5.0 * 0.0087);
  EXPECT_NEAR(variance, 1.5, 0.1);
  EXPECT_NEAR(static_cast<double>(empty) / frames, std::exp(-1.5),
              5.0 * 0.0029);
  // Uniform azimuth: mean 0 with std w / sqrt(12 n); half of them right.
  const double w = config.camera.width_of_view_rad();
  EXPECT_NEAR(azimuth_sum / total, 0.0, 5.0 * w / std::sqrt(12.0 * total));
  EXPECT_NEAR(static_cast<double>(right) / total, 0.5,
              5.0 * 0.5 / std::sqrt(static_cast<double>(total)));
}

TEST(Clutter, LeavesTheObjectsBearingsAsTheyWere) {
  Config config;
  config.scenario.obstacles = 2;
  const RandomStreams streams(5, 2);
  const Scenario scenario = DrawScenario(config.scenario, streams);
  CameraOptions cluttered = config.camera;
  cluttered.false_alarm_rate = 3.0;
  const SimulatedCamera ideal(scenario, config.camera, streams, 1);
  const SimulatedCamera camera(scenario, cluttered, streams, 1);
  const auto objects = static_cast<std::size_t>(scenario.object_count());
  std::vector<std::optional<Sighting>> a(objects),
      b(objects +
        static_cast<std::size_t>(Camera(cluttered).ClutterCapacity()));
  int false_alarms = 0;
  for (long long k = 0; k < 500; ++k) {
    ASSERT_TRUE(ideal.Measure(k, scenario.uav, a));
    ASSERT_TRUE(camera.Measure(k, scenario.uav, b));
    for (std::size_t j = 0; j < objects; ++j) {
      ASSERT_TRUE(a[j] && b[j]);
      EXPECT_EQ(a[j]->bearing.azimuth, b[j]->bearing.azimuth);
      EXPECT_EQ(a[j]->bearing.elevation, b[j]->bearing.elevation);
    }
    for (std::size_t i = objects; i < b.size(); ++i)
      false_alarms += b[i] ? 1 : 0;
  }
  EXPECT_GT(false_alarms, 1000);  // 3 per frame over 500 frames
  // A span with room for the objects only gets no false alarms.
  std::vector<std::optional<Sighting>> narrow(objects);
  ASSERT_TRUE(camera.Measure(0, scenario.uav, narrow));
}

}  // namespace
}  // namespace avoidlab
