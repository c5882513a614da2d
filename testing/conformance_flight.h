#pragma once

// The flight and the checks the estimator conformance suite
// (estimator_conformance.h) flies its estimators with.

#include <Eigen/Core>

#include "avoidlab/estimators/estimator.h"
#include "avoidlab/plant/bearing.h"
#include "avoidlab/plant/uav.h"

namespace avoidlab::testing_support {

// 10 s straight at 15 m/s, then 20 s weaving (parallax), dt = 0.02 s;
// obstacle about 290 m away, 32 deg off the track.
struct WeavingFlight {
  static constexpr double kDt = 0.02;
  static constexpr int kSteps = 1500;
  Eigen::Vector3d obstacle{240.0, 150.0, -60.0};

  static Eigen::Vector3d Acceleration(int k);
  static UavState Start();
};

// The bearing of `relative` plus `noise` (azimuth wrapped).
Bearing BearingFrom(const Eigen::Vector3d& relative,
                    const Eigen::Vector2d& noise);

// Finite, symmetric to 1e-9 of its norm, and Cholesky-factorisable.
// Of any size up to kMaxNativeSize (a 3x3 inertial covariance too).
bool SymmetricPositiveDefinite(const NativeMatrix& P);

}  // namespace avoidlab::testing_support
