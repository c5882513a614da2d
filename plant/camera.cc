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
  EnumMember(v, "noise_model", kBearingNoiseModelNames,
             "range_dependent: eq 16-17 (m0, delta, w_v); constant: "
             "sigma_deg on each angle at every range (the bearings-only "
             "benchmark's sensor).",
             noise_model);
  v.Real({"sigma_deg", Positive(), "deg",
          "noise_model = constant: the std of each bearing angle "
          "(benchmark: 1.5 or 2)."},
         sigma_deg);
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
  return Bearing{WrapAngle(b(0) + sigma * standard_normals(0)),
                 b(1) + sigma * standard_normals(1)};
}

}  // namespace avoidlab
