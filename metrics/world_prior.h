#pragma once

// What the world tells of an object before its bearings, as the bounds
// take it (cramer_rao.h, posterior_cramer_rao.h): the spread of its range
// guess, and of a moving obstacle's velocity -- the spread the encounter
// family draws it with, centred on the truth. The bounds are those of an
// estimator that knew these spreads.
//   range guess   paper, intruder: uniform within +-range_guess_error of the
//                 truth, std range_guess_error r / sqrt 3 (RangeGuessSigma);
//                 scripted: Gaussian, range_guess_sigma
//   velocity      intruder: the draw's own covariance (speed uniform in
//                 [speed_min, speed_max], heading the UAV's plus an angle
//                 uniform in [angle_min_deg, angle_max_deg], level);
//                 scripted: speed_sigma along the first line of sight,
//                 the true speed times course_sigma_deg across it, and
//                 speed_sigma vertically (the bearings-only literature's
//                 prior); paper: the obstacles start still
//   Each velocity std has a floor of 1 mm/s, so that what the world knows
//   exactly (an intruder's level flight) stays finite information.

#include <Eigen/Core>

#include "avoidlab/plant/scenario.h"

namespace avoidlab {

// The std of object `object`'s range guess at true range `range` [m].
double RangeGuessStd(const ScenarioOptions& options, double range);

// The covariance of obstacle `obstacle`'s initial velocity [m^2/s^2] for a
// scenario that starts as `start`, the first line of sight `relative`.
Eigen::Matrix3d VelocityPriorCovariance(const ScenarioOptions& options,
                                        const Scenario& start, int obstacle,
                                        const Eigen::Vector3d& relative);

}  // namespace avoidlab
