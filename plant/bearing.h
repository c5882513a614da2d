#pragma once

// A bearing measurement of an object: azimuth and elevation of the relative
// vector X_ob - X in F_U (paper eq 5, Fig 3), and the range-dependent noise
// model of eq 16-17 shared by the world's camera and the filters' R_k.

#include <Eigen/Core>
#include <cmath>

#include "avoidlab/plant/spherical.h"

namespace avoidlab {

struct Bearing {
  double azimuth = 0.0;    // theta [rad], (-pi, pi]
  double elevation = 0.0;  // phi [rad]
};

// Noise-free bearing of a relative Cartesian vector (eq 6b-6c).
template <class T>
Eigen::Matrix<T, 2, 1> BearingOf(const Vector3<T>& relative) {
  using std::atan2;
  using std::sqrt;
  return {atan2(relative.y(), relative.x()),
          atan2(relative.z(), sqrt(relative.x() * relative.x() +
                                   relative.y() * relative.y()))};
}

// Standard deviation of each bearing angle, eq 16-17:
// m = m0 (1 - delta^r) [%], sigma = m * w_v / 100 / 3 with w_v in radians.
inline double BearingNoiseSigma(double range, double m0, double delta,
                                double width_of_view_rad) {
  const double m = m0 * (1.0 - std::pow(delta, range));
  return m * width_of_view_rad / 100.0 / 3.0;
}

// d log sigma / d range of BearingNoiseSigma [1/m]: -ln(delta) delta^r /
// (1 - delta^r), the same for every m0 and w_v.
inline double BearingNoiseLogSlope(double range, double delta) {
  const double d = std::pow(delta, range);
  return -std::log(delta) * d / (1.0 - d);
}

}  // namespace avoidlab
