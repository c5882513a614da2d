// The navigation error: its stationary std, its step-to-step correlation
// phi = exp(-dt / tau), white when tau = 0, the believed state, and the
// attitude's turn of a bearing.

#include "avoidlab/plant/navigation_error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace avoidlab {
namespace {

struct Moments {
  double variance = 0.0;
  double lag_one = 0.0;  // correlation of consecutive steps
};

Moments PositionMoments(const NavigationErrorOptions& o, double dt, int steps) {
  const RandomStreams streams(3, 9);
  NavigationError e(o, streams, dt);
  double sum2 = 0.0, sum_lag = 0.0, previous = 0.0;
  for (int k = 0; k < steps; ++k) {
    e.Advance(k);
    const double x = e.position_error()(0);
    sum2 += x * x;
    if (k > 0) sum_lag += x * previous;
    previous = x;
  }
  return {sum2 / steps, sum_lag / (steps - 1) / (sum2 / steps)};
}

TEST(NavigationError, GaussMarkovStdAndCorrelation) {
  NavigationErrorOptions o;
  o.position_sigma = 2.0;
  o.correlation_time_s = 0.5;
  const double dt = 0.02;
  const int steps = 400000;
  const Moments m = PositionMoments(o, dt, steps);
  const double phi = std::exp(-dt / o.correlation_time_s);
  // An AR(1) series of N steps holds about N (1 - phi) / (1 + phi)
  // independent draws: 4000 here, so the variance is within a few
  // percent.
  const double independent = steps * (1.0 - phi) / (1.0 + phi);
  EXPECT_NEAR(m.variance, 4.0, 4.0 * 5.0 * std::sqrt(2.0 / independent));
  EXPECT_NEAR(m.lag_one, phi, 5.0 * (1.0 - phi * phi) / std::sqrt(independent));
  o.correlation_time_s = 0.0;  // white
  const Moments white = PositionMoments(o, dt, 100000);
  EXPECT_NEAR(white.variance, 4.0, 4.0 * 5.0 * std::sqrt(2.0 / 100000));
  EXPECT_NEAR(white.lag_one, 0.0, 5.0 / std::sqrt(100000.0));
}

TEST(NavigationError, BelievedStateAndTurnedBearing) {
  NavigationErrorOptions o;
  o.position_sigma = 1.0;
  o.velocity_sigma = 0.5;
  const RandomStreams streams(1, 0);
  NavigationError e(o, streams, 0.02);
  e.Advance(0);
  UavState truth;
  truth.position = {10.0, 20.0, 30.0};
  truth.velocity = {15.0, 0.0, 0.0};
  const UavState b = e.Believed(truth);
  EXPECT_EQ(b.position, truth.position + e.position_error());
  EXPECT_EQ(b.velocity, truth.velocity + e.velocity_error());
  EXPECT_NE(e.position_error(), Eigen::Vector3d::Zero());
  // No attitude error: the bearing is untouched, bit for bit.
  const Bearing bearing{0.3, -0.1};
  EXPECT_EQ(e.Turned(bearing).azimuth, bearing.azimuth);
  EXPECT_EQ(e.Turned(bearing).elevation, bearing.elevation);
  // A yaw error alone adds itself to the azimuth of a level bearing.
  o = NavigationErrorOptions{};
  o.attitude_sigma_deg = 1.0;
  NavigationError turned(o, streams, 0.02);
  turned.Advance(0);
  const Eigen::Vector3d a = turned.attitude_error();
  ASSERT_GT(a.norm(), 0.0);
  const Bearing level{0.3, 0.0};
  const Bearing t = turned.Turned(level);
  // To first order the line of sight u turns to u + omega x u, omega =
  // (roll, pitch, yaw): the azimuth gains the yaw, the elevation roll sin
  // az - pitch cos az (second-order terms: (1 degree)^2, 3e-4 rad).
  EXPECT_NEAR(t.azimuth, 0.3 + a(2), 1e-3);
  EXPECT_NEAR(t.elevation, a(0) * std::sin(0.3) - a(1) * std::cos(0.3), 1e-3);
}

TEST(NavigationErrorOptions, NegativeStdIsRefusedByName) {
  NavigationErrorOptions o;
  o.attitude_sigma_deg = -1.0;
  const Status s = o.Validate();
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("navigation.attitude_sigma_deg"), std::string::npos)
      << s.reason();
}

}  // namespace
}  // namespace avoidlab
