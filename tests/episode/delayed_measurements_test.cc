// Camera latency: the bearings of step k arrive at step k + L, measurement
// instants and gaps included, and nothing arrives before step L.

#include "avoidlab/episode/delayed_measurements.h"

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "avoidlab/config/config.h"
#include "avoidlab/episode/episode.h"
#include "avoidlab/episode/turned_measurements.h"
#include "avoidlab/plant/navigation_error.h"

namespace avoidlab {
namespace {

// Measures on even steps only: object 0's azimuth is the step, object 1
// is seen on steps divisible by 4.
class StepStamps final : public MeasurementSource {
 public:
  bool Measure(long long k, const UavState&,
               std::span<std::optional<Sighting>> out) const override {
    for (auto& o : out) o.reset();
    if (k % 2 != 0) return false;
    out[0] = Sighting{Bearing{static_cast<double>(k), 0.0}, 1.0};
    if (k % 4 == 0)
      out[1] = Sighting{Bearing{-static_cast<double>(k), 0.0}, 2.0};
    return true;
  }
};

TEST(DelayedMeasurements, DeliversEachStepsBearingsLSteps) {
  const StepStamps source;
  for (const int delay : {1, 3, 4}) {
    const DelayedMeasurements delayed(source, delay, 2);
    std::vector<std::optional<Sighting>> out(2);
    for (long long k = 0; k < 40; ++k) {
      const bool measured = delayed.Measure(k, UavState{}, out);
      const long long taken = k - delay;
      const bool instant = taken >= 0 && taken % 2 == 0;
      ASSERT_EQ(measured, instant) << "delay " << delay << " step " << k;
      ASSERT_EQ(out[0].has_value(), instant);
      if (instant) {
        EXPECT_EQ(out[0]->bearing.azimuth, static_cast<double>(taken));
      }
      ASSERT_EQ(out[1].has_value(), instant && taken % 4 == 0);
      if (out[1]) {
        EXPECT_EQ(out[1]->bearing.azimuth, -static_cast<double>(taken));
        EXPECT_EQ(out[1]->sigma, 2.0);
      }
    }
  }
}

// With an attitude error and a latency, a bearing is turned by the error
// of the step it is taken, not of the step it arrives.
TEST(DelayedMeasurements, TurnedWhenTakenNotWhenDelivered) {
  const StepStamps source;
  NavigationErrorOptions o;
  o.attitude_sigma_deg = 2.0;
  o.correlation_time_s = 0.1;
  const RandomStreams streams(5, 1);
  NavigationError navigation(o, streams, 0.02);
  NavigationError replica(o, streams, 0.02);
  const TurnedMeasurements turned(source, navigation);
  const int delay = 3;
  const DelayedMeasurements delayed(turned, delay, 2);
  std::vector<Bearing> expected;
  std::vector<std::optional<Sighting>> out(2), raw(2);
  for (long long k = 0; k < 30; ++k) {
    navigation.Advance(k);
    replica.Advance(k);
    source.Measure(k, UavState{}, raw);
    expected.push_back(raw[0] ? replica.Turned(raw[0]->bearing) : Bearing{});
    delayed.Measure(k, UavState{}, out);
    if (k >= delay && (k - delay) % 2 == 0) {
      ASSERT_TRUE(out[0].has_value());
      const Bearing& e = expected[static_cast<std::size_t>(k - delay)];
      EXPECT_EQ(out[0]->bearing.azimuth, e.azimuth) << k;
      EXPECT_EQ(out[0]->bearing.elevation, e.elevation) << k;
    }
  }
}

// In an episode: a latency changes the flight but not the world's draws,
// and a latency that is no whole number of steps, or as long as the
// flight, is refused naming the key.
TEST(DelayedMeasurements, EpisodeWithLatency) {
  Config config;
  const EpisodeResult ideal = RunEpisode(config, 1, 0);
  config.camera.latency_s = 0.1;  // 5 steps
  ASSERT_TRUE(config.Validate().ok()) << config.Validate().reason();
  EXPECT_EQ(config.CameraLatencySteps(), 5);
  const EpisodeResult late = RunEpisode(config, 1, 0);
  EXPECT_EQ(late.status, RunStatus::kOk) << late.reason;
  EXPECT_NE(late.obstacles[0].closest_approach,
            ideal.obstacles[0].closest_approach);
  config.camera.latency_s = 0.03;
  Status s = config.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("camera.latency_s = 0.03"), std::string::npos)
      << s.reason();
  config.camera.latency_s = config.sim.time_limit;
  s = config.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("must be below sim.time_limit"), std::string::npos)
      << s.reason();
  // At most 100 000 steps of delay are held.
  config.sim.time_limit = 5000.0;
  config.camera.latency_s = 2500.0;
  s = config.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("125000 steps is above 100000"), std::string::npos)
      << s.reason();
}

}  // namespace
}  // namespace avoidlab
