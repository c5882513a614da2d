#pragma once

// Options of the moving-state filters' model of the object
// ([estimator.moving_object], read by cv_ekf, rp_cv_ekf, cv_ukf,
// cv_particle_filter and msc_ekf): the filter's own motion model and
// bearing-noise model (motion_model.h, bearing_model.h) and its prior on
// the object's velocity (moving_object_prior.h). The position prior is the
// shared one (eq 19, a1..a3, e_R).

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

// The frame the velocity prior is centred in: the first line of sight
// (towards the UAV), or the UAV's heading when the track starts.
enum class VelocityPriorFrame { kLineOfSight = 0, kOwnshipHeading = 1 };
inline constexpr std::array<std::string_view, 2> kVelocityPriorFrameNames = {
    "line_of_sight", "ownship_heading"};

// The velocity prior's shape: a Gaussian of speed_guess, speed_sigma and
// course_sigma_deg; or speed uniform in [speed_min, speed_max] and course
// uniform within course_spread_deg of the prior's direction (an encounter
// family's draw), which the particle filter draws exactly and the Gaussian
// filters take by its mean and covariance.
enum class VelocityPriorShape { kGaussian = 0, kUniformSpeedCourse = 1 };
inline constexpr std::array<std::string_view, 2> kVelocityPriorShapeNames = {
    "gaussian", "uniform_speed_course"};

struct MovingObjectOptions {
  static constexpr std::string_view kSection = "moving_object";
  static constexpr std::string_view kSectionDoc =
      "The moving-state filters' model of the object: motion, bearing "
      "noise and the velocity prior.";

  MovingBelief motion = MovingBelief::kNearlyConstantVelocity;
  double q = 0.01;  // white-acceleration density [m^2/s^3]
  BearingNoiseModel noise_model = BearingNoiseModel::kRangeDependent;
  double sigma_deg = 1.5;  // noise_model = constant
  // The velocity prior: speed_guess along the first line of sight towards
  // the UAV (the object heading for the UAV; 0: no direction), its std
  // along that direction, and a course std across it (the speed guess
  // times course_sigma_deg in radians, at least speed_sigma); vertically
  // speed_sigma.
  // With prior_frame = ownship_heading the prior's direction is instead
  // the UAV's heading plus course_deg, level.
  VelocityPriorFrame prior_frame = VelocityPriorFrame::kLineOfSight;
  double course_deg = 180.0;
  double speed_guess = 0.0;   // [m/s]
  double speed_sigma = 10.0;  // [m/s]
  // pi / sqrt 12 rad = 180 / (2 sqrt 3) deg.
  double course_sigma_deg = 180.0 / (2.0 * std::numbers::sqrt3);
  double vertical_speed_sigma = 0.0;  // [m/s]; 0: speed_sigma
  VelocityPriorShape prior_shape = VelocityPriorShape::kGaussian;
  double speed_min = 5.0;            // [m/s], uniform_speed_course
  double speed_max = 15.0;           // [m/s]
  double course_spread_deg = 180.0;  // half-width [deg]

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
    EnumMember(v, "prior_frame", kVelocityPriorFrameNames,
               "Where the velocity prior points: line_of_sight (speed_guess "
               "along the first line of sight towards the UAV) or "
               "ownship_heading (level, at course_deg from the UAV's "
               "heading when the track starts: an encounter model's "
               "prior).",
               prior_frame);
    v.Real({"course_deg", Closed(-360.0, 360.0), "deg",
            "prior_frame = ownship_heading: the prior's course relative to "
            "the UAV's heading (180: head-on)."},
           course_deg);
    v.Real({"speed_guess", NonNegative(), "m/s",
            "Prior speed along the prior's direction (0: a velocity prior "
            "centred on zero)."},
           speed_guess);
    v.Real({"speed_sigma", Positive(), "m/s",
            "Prior std of the speed along that direction (and of the "
            "vertical speed unless vertical_speed_sigma is set).",
            SearchLog(0.01, 100.0)},
           speed_sigma);
    v.Real({"course_sigma_deg", Positive(), "deg",
            "Prior std of the course: the velocity's std across the prior's "
            "direction is speed_guess times this (in radians), at least "
            "speed_sigma (pi/sqrt 12 rad: a course uniform over all "
            "directions)."},
           course_sigma_deg);
    v.Real({"vertical_speed_sigma", NonNegative(), "m/s",
            "Prior std of the vertical speed (0: speed_sigma).",
            SearchLog(0.01, 100.0)},
           vertical_speed_sigma);
    EnumMember(v, "prior_shape", kVelocityPriorShapeNames,
               "The velocity prior's shape: gaussian (speed_guess, "
               "speed_sigma, course_sigma_deg) or uniform_speed_course "
               "(speed uniform in [speed_min, speed_max], course uniform "
               "within course_spread_deg of the prior's direction, the "
               "vertical speed Gaussian with vertical_speed_sigma; the "
               "particle filter draws it exactly, the Gaussian filters take "
               "its mean and covariance).",
               prior_shape);
    v.Real({"speed_min", NonNegative(), "m/s",
            "prior_shape = uniform_speed_course: the least speed."},
           speed_min);
    v.Real({"speed_max", Positive(), "m/s",
            "prior_shape = uniform_speed_course: the greatest speed."},
           speed_max);
    v.Real({"course_spread_deg", Closed(0.0, 180.0), "deg",
            "prior_shape = uniform_speed_course: the course's half-width "
            "around the prior's direction (180: every direction)."},
           course_spread_deg);
  }
  Status Validate() const {
    if (Status s = CheckOptionFields(*this, "estimator.moving_object");
        !s.ok()) {
      return s;
    }
    return CheckOrdered("estimator.moving_object", "speed_min", speed_min,
                        "speed_max", speed_max);
  }
};

}  // namespace avoidlab
