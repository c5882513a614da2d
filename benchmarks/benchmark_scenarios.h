#pragma once

// Recorded prediction intervals shared by the propagator and estimator
// benchmarks: the spherical EKF's post-update (x, P) and the UAV motion of
// each 0.02 s interval, from seeded runs with noisy bearings. Every
// propagator is timed and scored on identical inputs.

#include <Eigen/Core>
#include <vector>

#include "avoidlab/estimators/estimator.h"
#include "avoidlab/estimators/relative_propagator.h"

namespace avoidlab::bench {

inline constexpr double kDt = 0.02;  // s, the paper's step

struct Interval {
  UavMotion motion;
  Eigen::Vector3d x;
  Eigen::Matrix3d P;
};

// A straight 10 s pre-run at 15 m/s towards an object ~400 m ahead with an
// offset (the paper's Step 4), noisy bearings (eq 16-17), updates every
// step: 500 intervals.
const std::vector<Interval>& PrerunIntervals();

// A manoeuvring approach (lateral acceleration) from ~90 m down to ~10 m
// range: the hardest part of the flight envelope for the propagators
// (docs/NOTES.md §6: errors grow like dt^2 / r^2).
const std::vector<Interval>& CloseIntervals();

// P after each interval from a CVODE reference at rtol 1e-12, atol 0
// (itself checked against RK4 with 256 sub-steps in the tests).
const std::vector<Eigen::Matrix3d>& ReferenceCovariances(
    const std::vector<Interval>& intervals);

// Q of eq 30 as the continuous spectral density of eq 23.
Eigen::Matrix3d DefaultQ();

// max_ij |P_ij - R_ij| / sqrt(R_ii R_jj): the covariance error in units of
// the reference's standard deviations (scale free across r, theta, phi).
double RelativeCovarianceError(const Eigen::Matrix3d& P,
                               const Eigen::Matrix3d& reference);

// Largest RelativeCovarianceError of `propagator` over `intervals` (each
// interval started from its recorded input); negative if it failed.
double MaxCovarianceError(RelativePropagator& propagator,
                          const std::vector<Interval>& intervals);

}  // namespace avoidlab::bench
