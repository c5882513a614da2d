#include "avoidlab/plant/process_noise.h"

namespace avoidlab {

Eigen::Vector3d ProcessNoiseOptions::StepSigma(double dt) const {
  if (!enabled) return Eigen::Vector3d::Zero();
  const double scale =
      interpretation == NoiseInterpretation::kContinuous ? dt : 1.0;
  return (Eigen::Vector3d(q_x, q_y, q_z) * scale).cwiseSqrt();
}

void ProcessNoiseOptions::DescribeFields(FieldVisitor& v) {
  v.Boolean({"enabled",
             "Add truth process noise to the UAV position every step "
             "(paper: yes)."},
            enabled);
  v.Real({"q_x", NonNegative(), "m^2/s or m^2",
          "Noise intensity on the x position (eq 30 first entry: 0.2)."},
         q_x);
  v.Real({"q_y", NonNegative(), "m^2/s or m^2",
          "Noise intensity on the y position (eq 30: 0.025)."},
         q_y);
  v.Real({"q_z", NonNegative(), "m^2/s or m^2",
          "Noise intensity on the z position (eq 30: 0.025)."},
         q_z);
  EnumMember(v, "interpretation", kNoiseInterpretationNames,
             "continuous: q is a spectral density, per-step covariance q*dt; "
             "discrete: q is the per-step covariance (docs/NOTES.md §1.5).",
             interpretation);
}

}  // namespace avoidlab
