#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace avoidlab {

// Distance from point p to the segment [a, b] (closest approach between two
// samples, evaluated exactly on the chord).
inline double SegmentDistance(const Eigen::Vector3d& p,
                              const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s =
      len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

}  // namespace avoidlab
