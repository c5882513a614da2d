#include "avoidlab/plant/navigation_error.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "avoidlab/plant/spherical.h"

namespace avoidlab {

void NavigationErrorOptions::DescribeFields(FieldVisitor& v) {
  v.Real({"position_sigma", NonNegative(), "m",
          "Std of the navigation error of the UAV's position on each axis, "
          "as the estimators and guidance believe it (0: exact, the "
          "paper)."},
         position_sigma);
  v.Real({"velocity_sigma", NonNegative(), "m/s",
          "Std of the error of the UAV's velocity on each axis (0: exact)."},
         velocity_sigma);
  v.Real({"attitude_sigma_deg", NonNegative(), "deg",
          "Std of the attitude error about each axis: the camera's bearings "
          "reach the estimators turned by it (0: exact)."},
         attitude_sigma_deg);
  v.Real({"correlation_time_s", NonNegative(), "s",
          "Time constant of the first-order Gauss-Markov errors, phi = "
          "exp(-sim.dt / this) per step (0: a new error every step)."},
         correlation_time_s);
}

namespace {
// Sub-streams of Stream::kNavigation.
enum NavigationDraw : std::uint64_t { kPosition = 0, kVelocity, kAttitude };
}  // namespace

NavigationError::NavigationError(const NavigationErrorOptions& options,
                                 const RandomStreams& streams, double dt)
    : options_(options),
      streams_(streams),
      phi_(options.correlation_time_s > 0.0
               ? std::exp(-dt / options.correlation_time_s)
               : 0.0) {}

void NavigationError::Advance(long long k) {
  const auto step = static_cast<std::uint64_t>(k);
  const double keep = k == 0 ? 0.0 : phi_;
  const double fresh = std::sqrt(1.0 - keep * keep);
  auto advance = [&](Eigen::Vector3d& e, double sigma, std::uint64_t draw) {
    if (sigma <= 0.0) return;
    e = keep * e +
        fresh * sigma * streams_.Normal3(Stream::kNavigation, draw, step);
  };
  advance(position_, options_.position_sigma, kPosition);
  advance(velocity_, options_.velocity_sigma, kVelocity);
  advance(attitude_, options_.attitude_sigma_deg * std::numbers::pi / 180.0,
          kAttitude);
}

UavState NavigationError::Believed(const UavState& truth) const {
  UavState believed = truth;
  believed.position += position_;
  believed.velocity += velocity_;
  return believed;
}

Bearing NavigationError::Turned(const Bearing& bearing) const {
  if (options_.attitude_sigma_deg <= 0.0) return bearing;
  const Eigen::Vector3d los = SphericalToCartesian<double>(
      Eigen::Vector3d(1.0, bearing.azimuth, bearing.elevation));
  // Roll, pitch and yaw errors about x, y and z.
  const Eigen::Matrix3d turn =
      (Eigen::AngleAxisd(attitude_(2), Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(attitude_(1), Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(attitude_(0), Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  const Eigen::Vector2d b = BearingOf<double>(turn * los);
  return Bearing{b(0), b(1)};
}

}  // namespace avoidlab
