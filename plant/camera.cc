#include "avoidlab/plant/camera.h"

#include <cmath>

namespace avoidlab {

void CameraOptions::DescribeFields(FieldVisitor& v) {
  v.Real({"m0", OpenClosed(0.0, 100.0), "%",
          "Initial percentage measurement noise m0 of eq 16 (paper: 20)."},
         m0);
  v.Real({"delta", Open(0.0, 1.0), "",
          "Range shaping parameter delta of eq 16 (paper: 0.99)."},
         delta);
  v.Real({"width_of_view_deg", OpenClosed(0.0, 180.0), "deg",
          "Angular width of view w_v of eq 17, used in radians (paper: 120)."},
         width_of_view_deg);
  v.Boolean({"field_of_view_gate",
             "Drop measurements whose azimuth or elevation is outside "
             "+-w_v/2 (the paper assumes objects are always seen)."},
            field_of_view_gate);
  v.Real({"rate_hz", Positive(), "Hz",
          "Measurement rate; 1/(rate_hz*sim.dt) must be a whole number of "
          "steps (default 50 Hz = every 0.02 s step)."},
         rate_hz);
  v.Real({"latency_s", NonNegative(), "s",
          "Latency: a bearing taken at t reaches the tracks at t + "
          "latency_s, and they take it as measured then, from the UAV's "
          "state then (a filter unaware of the delay). A whole number of "
          "sim.dt steps, below sim.time_limit (0: none, the paper)."},
         latency_s);
  EnumMember(v, "noise_model", kBearingNoiseModelNames,
             "range_dependent: eq 16-17 (m0, delta, w_v); constant: "
             "sigma_deg on each angle at every range (the bearings-only "
             "benchmark's sensor).",
             noise_model);
  v.Real({"sigma_deg", Positive(), "deg",
          "noise_model = constant: the std of each bearing angle "
          "(benchmark: 1.5 or 2)."},
         sigma_deg);
  v.Real({"detection_probability", Closed(0.0, 1.0), "",
          "Probability that an obstacle is detected in a frame, at close "
          "range (1: always, the paper); each frame's draw comes from the "
          "detection stream, so the bearing noise stays the same. The "
          "destination is always seen."},
         detection_probability);
  v.Real({"detection_range_m", NonNegative(), "m",
          "Range at which the detection probability falls to half of "
          "detection_probability: P_D(r) = detection_probability / (1 + "
          "(r / detection_range_m)^detection_falloff) (0: the same at every "
          "range)."},
         detection_range_m);
  v.Real({"detection_falloff", Positive(), "",
          "The exponent of the detection probability's fall with range "
          "(detection_range_m > 0)."},
         detection_falloff);
  IntegerMember(v,
                {"image_pixels", 0, 1000000,
                 "Pixels across the width of view w_v on each axis: each "
                 "reported angle is rounded to the centre of its pixel, a "
                 "step of w_v / image_pixels (0: not quantised)."},
                image_pixels);
  v.Real({"false_alarm_rate", NonNegative(), "1/frame",
          "Mean number of false alarms per frame (clutter: birds, glints, "
          "ground features): a Poisson count, each bearing uniform in the "
          "field of view, from the clutter stream. Without labels only "
          "association.method = gnn, pda or jpda can tell them from the "
          "obstacles; perfect drops them (0: none, the paper)."},
         false_alarm_rate);
}

double Camera::NoiseSigma(double range) const {
  if (options_.noise_model == BearingNoiseModel::kConstant) {
    return options_.sigma_deg * std::numbers::pi / 180.0;
  }
  return BearingNoiseSigma(range, options_.m0, options_.delta,
                           options_.width_of_view_rad());
}

double Camera::NoiseLogSlope(double range) const {
  if (options_.noise_model == BearingNoiseModel::kConstant) return 0.0;
  return BearingNoiseLogSlope(range, options_.delta);
}

double Camera::DetectionProbability(double range) const {
  const double p = options_.detection_probability;
  if (options_.detection_range_m <= 0.0) return p;
  return p / (1.0 + std::pow(range / options_.detection_range_m,
                             options_.detection_falloff));
}

double Camera::PixelAngle() const {
  return options_.image_pixels > 0
             ? options_.width_of_view_rad() / options_.image_pixels
             : 0.0;
}

double Camera::ReportedSigma(double range) const {
  const double sigma = NoiseSigma(range);
  const double q = PixelAngle();
  return q > 0.0 ? std::sqrt(sigma * sigma + q * q / 12.0) : sigma;
}

bool Camera::InFieldOfView(const Eigen::Vector3d& relative) const {
  if (!options_.field_of_view_gate) return true;
  const Eigen::Vector2d b = BearingOf<double>(relative);
  const double half = 0.5 * options_.width_of_view_rad();
  return std::abs(b(0)) <= half && std::abs(b(1)) <= half;
}

std::optional<Bearing> Camera::Measure(
    const Eigen::Vector3d& relative,
    const Eigen::Vector2d& standard_normals) const {
  if (!InFieldOfView(relative)) return std::nullopt;
  const Eigen::Vector2d b = BearingOf<double>(relative);
  const double sigma = NoiseSigma(relative.norm());
  double azimuth = b(0) + sigma * standard_normals(0);
  double elevation = b(1) + sigma * standard_normals(1);
  // The pixel grid starts at the edge of the view, -w_v / 2.
  if (const double q = PixelAngle(); q > 0.0) {
    const double edge = 0.5 * options_.width_of_view_rad();
    azimuth = q * (std::floor((azimuth + edge) / q) + 0.5) - edge;
    elevation = q * (std::floor((elevation + edge) / q) + 0.5) - edge;
  }
  return Bearing{WrapAngle(azimuth), elevation};
}

int Camera::ClutterCapacity() const {
  const double rate = options_.false_alarm_rate;
  if (rate <= 0.0) return 0;
  return static_cast<int>(std::ceil(rate + 8.0 * std::sqrt(rate) + 16.0));
}

Bearing Camera::FalseAlarm(double u_azimuth, double u_elevation) const {
  const double w = options_.width_of_view_rad();
  return Bearing{(u_azimuth - 0.5) * w, (u_elevation - 0.5) * w};
}

}  // namespace avoidlab
