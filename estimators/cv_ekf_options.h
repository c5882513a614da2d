#pragma once

// Options of the constant-velocity EKF ([estimator.cv_ekf]): the filter's
// own motion model and bearing-noise model (motion_model.h,
// bearing_model.h) and its prior on the object's velocity. The position
// prior is the shared one (eq 19 mapped into Cartesian coordinates, a1..a3,
// e_R).

#include <array>
#include <numbers>
#include <string_view>

#include "avoidlab/common/fields.h"
#include "avoidlab/plant/camera.h"

namespace avoidlab {

// The motion models a moving-state filter can believe.
enum class MovingBelief { kConstantVelocity = 0, kNearlyConstantVelocity = 1 };
inline constexpr std::array<std::string_view, 2> kMovingBeliefNames = {
    "constant_velocity", "nearly_constant_velocity"};

struct CvEkfOptions {
  static constexpr std::string_view kSection = "cv_ekf";
  static constexpr std::string_view kSectionDoc =
      "The constant-velocity EKF (cv_ekf): its motion and bearing-noise "
      "models and its velocity prior.";

  MovingBelief motion = MovingBelief::kNearlyConstantVelocity;
  double q = 0.01;  // white-acceleration density [m^2/s^3]
  BearingNoiseModel noise_model = BearingNoiseModel::kRangeDependent;
  double sigma_deg = 1.5;  // noise_model = constant
  // The velocity prior: speed_guess along the first line of sight towards
  // the UAV (the object heading for the UAV; 0: no direction), its std
  // along that direction, and a course std across it (the speed guess
  // times course_sigma_deg in radians, at least speed_sigma); vertically
  // speed_sigma.
  double speed_guess = 0.0;   // [m/s]
  double speed_sigma = 10.0;  // [m/s]
  // pi / sqrt 12 rad = 180 / (2 sqrt 3) deg.
  double course_sigma_deg = 180.0 / (2.0 * std::numbers::sqrt3);

  void DescribeFields(FieldVisitor& v) {
    EnumMember(v, "motion", kMovingBeliefNames,
               "The filter's motion model: constant_velocity, or "
               "nearly_constant_velocity with white acceleration of density "
               "q.",
               motion);
    v.Real({"q", NonNegative(), "m^2/s^3",
            "The filter's white-acceleration spectral density "
            "(nearly_constant_velocity).",
            SearchLog(1e-8, 10.0)},
           q);
    EnumMember(v, "noise_model", kBearingNoiseModelNames,
               "The filter's bearing noise: range_dependent (eq 16-17 with "
               "estimator.m0, delta, width_of_view_deg) or constant "
               "(sigma_deg).",
               noise_model);
    v.Real({"sigma_deg", Positive(), "deg",
            "noise_model = constant: the filter's std of each bearing "
            "angle."},
           sigma_deg);
    v.Real({"speed_guess", NonNegative(), "m/s",
            "Prior speed along the first line of sight towards the UAV (0: "
            "a velocity prior centred on zero)."},
           speed_guess);
    v.Real({"speed_sigma", Positive(), "m/s",
            "Prior std of the speed along that direction, and of the "
            "vertical speed.",
            SearchLog(0.01, 100.0)},
           speed_sigma);
    v.Real({"course_sigma_deg", Positive(), "deg",
            "Prior std of the course: the velocity's std across the line of "
            "sight is speed_guess times this (in radians), at least "
            "speed_sigma (pi/sqrt 12 rad: a course uniform over all "
            "directions)."},
           course_sigma_deg);
  }
  Status Validate() const {
    return CheckOptionFields(*this, "estimator.cv_ekf");
  }
};

}  // namespace avoidlab
