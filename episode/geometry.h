#pragma once

// The geometry of one step of the flight: the UAV and an object both move
// linearly over it, so their relative position runs along a segment from
// `a` (the step's start) to `b` (its end), and every closest approach is
// evaluated exactly on that chord. z is vertical (F_I), x and y horizontal.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace avoidlab {

// The parameter s in [0, 1] of the point of the segment [a, b] closest to
// p.
inline double SegmentClosestParameter(const Eigen::Vector3d& p,
                                      const Eigen::Vector3d& a,
                                      const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  return len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
}

// Distance from point p to the segment [a, b].
inline double SegmentDistance(const Eigen::Vector3d& p,
                              const Eigen::Vector3d& a,
                              const Eigen::Vector3d& b) {
  const double s = SegmentClosestParameter(p, a, b);
  return (a + s * (b - a) - p).norm();
}

// The smallest horizontal distance from the vertical axis through the
// origin to the relative segment [a, b].
inline double HorizontalSegmentDistance(const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b) {
  const Eigen::Vector3d flat_a(a.x(), a.y(), 0.0);
  const Eigen::Vector3d flat_b(b.x(), b.y(), 0.0);
  return SegmentDistance(Eigen::Vector3d::Zero(), flat_a, flat_b);
}

// True when the relative segment [a, b] passes inside the vertical
// cylinder of radius `horizontal` and half-height `vertical` centred on
// the origin: some s in [0, 1] has |(a + s (b - a))_xy| < horizontal and
// |(a + s (b - a))_z| < vertical (both strict, the NMAC convention).
inline bool SegmentEntersCylinder(const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, double horizontal,
                                  double vertical) {
  const Eigen::Vector3d d = b - a;
  double lo = 0.0, hi = 1.0;
  // Vertical: |a_z + s d_z| < vertical.
  if (d.z() == 0.0) {
    if (!(std::abs(a.z()) < vertical)) return false;
  } else {
    double s1 = (-vertical - a.z()) / d.z(), s2 = (vertical - a.z()) / d.z();
    if (s1 > s2) std::swap(s1, s2);
    lo = std::max(lo, s1);
    hi = std::min(hi, s2);
  }
  // Horizontal: |a_h + s d_h|^2 < horizontal^2, a quadratic in s.
  const double qa = d.x() * d.x() + d.y() * d.y();
  const double qb = 2.0 * (a.x() * d.x() + a.y() * d.y());
  const double qc = a.x() * a.x() + a.y() * a.y() - horizontal * horizontal;
  if (qa == 0.0) {
    if (!(qc < 0.0)) return false;
  } else {
    const double disc = qb * qb - 4.0 * qa * qc;
    if (!(disc > 0.0)) return false;
    const double root = std::sqrt(disc);
    lo = std::max(lo, (-qb - root) / (2.0 * qa));
    hi = std::min(hi, (-qb + root) / (2.0 * qa));
  }
  // Open intervals: an overlap of one point only touches the boundary.
  return lo < hi;
}

// The closest point of approach predicted from a relative state, the
// quantity avoidance acts on: with the object at r = p - X and moving at
// w = v - V relative to the UAV, both on straight lines from now, the
// closest approach comes t* = max(0, -r.w / |w|^2) from now, at the miss
// distance |r + w t*| (t* = 0 when they do not close, or w = 0).
struct CpaPrediction {
  double miss = 0.0;  // [m]
  double time = 0.0;  // from now [s]
};

inline CpaPrediction PredictCpa(const Eigen::Vector3d& r,
                                const Eigen::Vector3d& w) {
  const double w2 = w.squaredNorm();
  const double t = w2 > 0.0 ? std::max(0.0, -r.dot(w) / w2) : 0.0;
  return {(r + w * t).norm(), t};
}

}  // namespace avoidlab
