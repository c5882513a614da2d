#pragma once

// The world's camera: produces noisy bearings of the true objects. Its noise
// parameters belong to the plant; filters keep their own copies.

#include <Eigen/Core>
#include <array>
#include <numbers>
#include <optional>
#include <string_view>

#include "avoidlab/common/fields.h"
#include "avoidlab/plant/bearing.h"

namespace avoidlab {

// The std of each bearing angle: range_dependent is eq 16-17 (m0, delta,
// w_v); constant is sigma_deg at every range (the bearings-only
// benchmark's sensor).
enum class BearingNoiseModel { kRangeDependent = 0, kConstant = 1 };
inline constexpr std::array<std::string_view, 2> kBearingNoiseModelNames = {
    "range_dependent", "constant"};

struct CameraOptions {
  double m0 = 20.0;                  // initial percentage noise m0 (eq 16) [%]
  double delta = 0.99;               // range shaping parameter delta (eq 16)
  double width_of_view_deg = 120.0;  // w_v, horizontal and vertical (eq 17)
  bool field_of_view_gate = false;   // no measurement outside +-w_v/2
  double rate_hz = 50.0;             // measurement rate; a multiple of sim.dt
  double latency_s =
      0.0;  // a bearing taken at t reaches the tracks at t + this
  BearingNoiseModel noise_model = BearingNoiseModel::kRangeDependent;
  double sigma_deg = 1.5;  // noise_model = constant [deg]
  // Detection of an obstacle, P_D(r) = detection_probability /
  // (1 + (r / detection_range_m)^detection_falloff); detection_range_m = 0:
  // detection_probability at every range (1: always seen, the paper).
  double detection_probability = 1.0;
  double detection_range_m = 0.0;  // [m]
  double detection_falloff = 4.0;
  // Bearings rounded to the centre of one of image_pixels pixels across
  // w_v on each axis (0: not quantised).
  int image_pixels = 0;
  // False alarms per frame: a Poisson number, each uniform in the field
  // of view (+-w_v/2 on both angles), drawn from the clutter stream (0:
  // none, the paper).
  double false_alarm_rate = 0.0;

  // The imperfections of a real camera (docs/world.md): each draws from a
  // stream of its own or from none, so they leave the encounter and every
  // bearing they do not touch as they were.
  static constexpr std::array<std::string_view, 6> kImperfectionKeys = {
      "detection_probability", "detection_range_m", "detection_falloff",
      "image_pixels",          "latency_s",         "false_alarm_rate"};
  bool imperfect() const {
    return latency_s > 0.0 || detection_probability < 1.0 ||
           detection_range_m > 0.0 || image_pixels > 0 ||
           false_alarm_rate > 0.0;
  }

  double width_of_view_rad() const {
    return width_of_view_deg * std::numbers::pi / 180.0;
  }
  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "camera"); }
};

class Camera {
 public:
  explicit Camera(const CameraOptions& options) : options_(options) {}

  const CameraOptions& options() const { return options_; }
  double NoiseSigma(double range) const;
  // d log sigma / d range [1/m]: what the size of the noise tells about
  // the range (0 for constant noise).
  double NoiseLogSlope(double range) const;
  bool InFieldOfView(const Eigen::Vector3d& relative) const;
  // P_D(r): the probability an obstacle at range r is detected in a frame.
  double DetectionProbability(double range) const;
  // The pixel's angular size w_v / image_pixels [rad] (0: not quantised).
  double PixelAngle() const;
  // The std of each reported angle: the noise and, when quantised, the
  // pixel's uniform rounding error, sqrt(sigma^2 + q^2 / 12).
  double ReportedSigma(double range) const;

  // Bearing of `relative` (= X_ob - X) corrupted by sigma(r) times the two
  // given standard normal draws, then rounded to its pixel's centre when
  // quantised; nullopt when gated out of the field of view.
  std::optional<Bearing> Measure(const Eigen::Vector3d& relative,
                                 const Eigen::Vector2d& standard_normals) const;

  // The most false alarms one frame holds: a Poisson count above it (odds
  // below 1e-12 at every rate) is cut there. 0 without false alarms.
  int ClutterCapacity() const;
  // A false alarm from two uniform draws in (0, 1): uniform over the
  // field of view.
  Bearing FalseAlarm(double u_azimuth, double u_elevation) const;

 private:
  CameraOptions options_;
};

}  // namespace avoidlab
