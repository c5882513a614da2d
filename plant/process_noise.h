#pragma once

// Truth process noise: the paper adds noise "with covariance eq 30" to the
// UAV's position at every iteration (docs/NOTES.md §1.9). It is a truth-only
// perturbation; the estimators know the perturbed position as the UAV's
// position, but their motion model does not contain the jump.

#include <Eigen/Core>
#include <array>
#include <string_view>

#include "avoidlab/common/fields.h"

namespace avoidlab {

// How a diagonal noise intensity q is turned into a per-step covariance:
// continuous = spectral density (q * dt per step), discrete = q per step.
enum class NoiseInterpretation { kContinuous = 0, kDiscrete = 1 };
inline constexpr std::array<std::string_view, 2> kNoiseInterpretationNames = {
    "continuous", "discrete"};

struct ProcessNoiseOptions {
  bool enabled = true;
  // Intensities for the x, y and z position (eq 30 read in metres).
  double q_x = 0.2;
  double q_y = 0.025;
  double q_z = 0.025;
  NoiseInterpretation interpretation = NoiseInterpretation::kContinuous;

  // Per-step standard deviations for time step dt.
  Eigen::Vector3d StepSigma(double dt) const;

  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "process_noise"); }
};

}  // namespace avoidlab
