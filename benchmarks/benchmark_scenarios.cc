#include "benchmarks/benchmark_scenarios.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "avoidlab/estimators/cvode_propagator.h"
#include "avoidlab/estimators/relative_ekf.h"
#include "avoidlab/plant/bearing.h"

namespace avoidlab::bench {

namespace {

// Runs the default spherical EKF (RK4) against a static object and records
// the input of every prediction interval for which keep(true range) holds.
template <class Acceleration>
std::vector<Interval> Record(const Eigen::Vector3d& object,
                             const UavState& start, Acceleration&& command,
                             double range_guess_factor, double noise, int steps,
                             double min_range, double max_range) {
  EstimatorOptions options;
  options.propagator = PropagatorKind::kRk4;
  SphericalEkf ekf(options);
  std::mt19937 rng(20120301);
  std::normal_distribution<double> normal(0.0, 1.0);
  UavState uav = start;
  auto measure = [&](const UavState& u) {
    const Eigen::Vector3d rel = object - u.position;
    const double sigma =
        BearingNoiseSigma(rel.norm(), 20.0, 0.99, options.width_of_view_rad());
    const Eigen::Vector2d b = BearingOf<double>(rel);
    return Bearing{b(0) + noise * sigma * normal(rng),
                   b(1) + noise * sigma * normal(rng)};
  };
  std::vector<Interval> out;
  if (!ekf.Initialize(uav, measure(uav),
                      range_guess_factor * (object - uav.position).norm())
           .ok()) {
    return out;
  }
  for (int k = 0; k < steps; ++k) {
    const Eigen::Vector3d acceleration =
        command((object - uav.position).norm());
    const UavMotion motion{uav, acceleration, kDt};
    const NativeEstimate native = ekf.Native();
    // Selected by the filter's own range: that is what the propagator sees.
    if (native.x(0) >= min_range && native.x(0) <= max_range) {
      out.push_back({motion, native.x, native.P});
    }
    if (!ekf.Predict(motion).ok()) break;
    uav = PropagateUav(uav, acceleration, kDt);
    if (!ekf.Update(uav, measure(uav)).ok()) break;
  }
  return out;
}

}  // namespace

const std::vector<Interval>& PrerunIntervals() {
  static const std::vector<Interval> intervals = [] {
    UavState start;
    start.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
    return Record(
        Eigen::Vector3d(400.0, 30.0, -20.0), start,
        [](double) { return Eigen::Vector3d::Zero().eval(); }, 1.3, 1.0, 500,
        0.0, 1e9);
  }();
  return intervals;
}

const std::vector<Interval>& CloseIntervals() {
  static const std::vector<Interval> intervals = [] {
    UavState start;
    start.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
    // The straight path passes the object at 15.5 m, near the safety
    // radius of the default scenario (20 m); inside 40 m the UAV turns away
    // hard (14 m/s^2; the guidance limit is 20 per axis). Noise-free
    // bearings so that the filter's range follows the true one; records
    // the intervals with estimated range 90 m .. 10 m.
    return Record(
        Eigen::Vector3d(200.0, 15.0, -4.0), start,
        [](double range) {
          return range < 40.0 ? Eigen::Vector3d(0.0, -12.0, 7.0)
                              : Eigen::Vector3d::Zero().eval();
        },
        1.0, 0.0, 2000, 10.0, 90.0);
  }();
  return intervals;
}

Eigen::Matrix3d DefaultQ() {
  const EstimatorOptions o;
  return Eigen::Vector3d(o.q_range, o.q_azimuth, o.q_elevation).asDiagonal();
}

const std::vector<Eigen::Matrix3d>& ReferenceCovariances(
    const std::vector<Interval>& intervals) {
  static std::map<const std::vector<Interval>*, std::vector<Eigen::Matrix3d>>
      cache;
  auto it = cache.find(&intervals);
  if (it != cache.end()) return it->second;
  CvodeOptions tight;
  tight.rtol = 1e-12;
  tight.atol = 0.0;
  tight.nonlinear_convergence_coef = 0.1;
  tight.first_step_reuse = 0;  // the reference is driven the classic way
  tight.freeze_error_weights = false;
  CvodePropagator reference(tight);
  std::vector<Eigen::Matrix3d> P_ref;
  for (const Interval& in : intervals) {
    Eigen::Vector3d x = in.x;
    Eigen::Matrix3d P = in.P;
    if (!reference.Propagate(in.motion, DefaultQ(), x, P).ok()) {
      P.setConstant(std::nan(""));
    }
    P_ref.push_back(P);
  }
  return cache.emplace(&intervals, std::move(P_ref)).first->second;
}

double RelativeCovarianceError(const Eigen::Matrix3d& P,
                               const Eigen::Matrix3d& reference) {
  double e = 0.0;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      e = std::max(e, std::abs(P(i, j) - reference(i, j)) /
                          std::sqrt(reference(i, i) * reference(j, j)));
    }
  }
  return e;
}

double MaxCovarianceError(RelativePropagator& propagator,
                          const std::vector<Interval>& intervals) {
  const std::vector<Eigen::Matrix3d>& P_ref = ReferenceCovariances(intervals);
  double worst = 0.0;
  for (std::size_t i = 0; i < intervals.size(); ++i) {
    Eigen::Vector3d x = intervals[i].x;
    Eigen::Matrix3d P = intervals[i].P;
    if (!propagator.Propagate(intervals[i].motion, DefaultQ(), x, P).ok()) {
      return -1.0;
    }
    worst = std::max(worst, RelativeCovarianceError(P, P_ref[i]));
  }
  return worst;
}

}  // namespace avoidlab::bench
