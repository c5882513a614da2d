#pragma once

// The filters' own beliefs and settings, the [estimator] config section.
// These are the filter's copies: tuning changes these, never the world's
// camera or process noise. The shared beliefs (P0 weights, e_R, the R_k
// model, Q of eq 30 and the propagator of eq 22-23) are given to every
// estimator's factory; each registered estimator's own options are a
// sub-section of their own (estimator_registry.h).

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "avoidlab/common/fields.h"
#include "avoidlab/estimators/cvode_options.h"
#include "avoidlab/estimators/options_section.h"
#include "avoidlab/plant/process_noise.h"

namespace avoidlab {

// How the spherical and inverse-depth EKFs integrate eq 22-23 between
// measurements.
enum class PropagatorKind { kRk4 = 0, kCvode = 1, kDiscrete = 2 };
inline constexpr std::array<std::string_view, 3> kPropagatorNames = {
    "rk4", "cvode", "discrete"};

// How the RK4 propagator carries P (rk4_propagator.h): RK4 on the joint
// (x, P) system, or through the transition matrix (positive definite by
// construction).
enum class Rk4Covariance { kJoint = 0, kTransition = 1 };
inline constexpr std::array<std::string_view, 2> kRk4CovarianceNames = {
    "joint", "transition"};

// The key of this track's own random stream (plant/random_streams.h,
// Stream::kEstimator): the seed of the study, the run and the object's
// index (obstacles first, then the destination). Not a config field (not
// described, never dumped): the track bank sets it in each track's copy of
// the options (episode/track_bank.cc). An estimator that draws random
// numbers (particle_filter) draws from this key only, so the world's noise
// is the same whatever estimator runs, and its draws do not depend on the
// thread or process that flies the run.
struct EstimatorRandomKey {
  std::uint64_t seed = 0;
  std::uint64_t run = 0;
  std::uint64_t object = 0;
};

// The groups of shared beliefs (the fields of EstimatorBeliefs) an estimator
// can read. A registration lists those it reads (EstimatorRegistration::
// reads); a group's tunables apply to a config (the tuning space, `tune
// --list`, the key table's applies-when) only when a track flies an
// estimator that reads the group, and the manifest records the groups of
// each track's estimator. min_range applies to every estimator.
enum class SharedBelief {
  // Q of eq 30: q_range, q_azimuth, q_elevation, q_interpretation.
  kProcessNoise = 0,
  // eq 19's range variance a1 e_R^2: a1, e_r_fraction.
  kRangePrior = 1,
  // eq 19's angle variances a2, a3 times (m0 w_v / 100)^2: a2, a3, m0,
  // width_of_view_deg.
  kAnglePrior = 2,
  // R_k of eq 16-17 and 28: m0, delta, width_of_view_deg.
  kMeasurementNoise = 3,
  // How eq 22-23 are integrated: propagator, rk4_substeps, rk4_covariance,
  // cvode.
  kPropagator = 4,
};
inline constexpr std::array<std::string_view, 5> kSharedBeliefNames = {
    "process_noise", "range_prior", "angle_prior", "measurement_noise",
    "propagator"};
// The keys of a group below [estimator] ("q_range", ..., "cvode").
std::vector<std::string_view> SharedBeliefKeys(SharedBelief group);

// When the fields of some groups apply: the readers of any of `groups`.
using SharedBeliefConditions =
    std::function<AppliesWhen(std::initializer_list<SharedBelief> groups)>;

// The beliefs several estimators share, handed to every factory.
struct EstimatorBeliefs {
  // Q of eq 30 (range, azimuth, elevation); the inverse-depth filters map
  // it into their coordinates.
  double q_range = 0.2;        // m^2/s (continuous) or m^2 per step
  double q_azimuth = 0.025;    // rad^2/s or rad^2 per step
  double q_elevation = 0.025;  // rad^2/s or rad^2 per step
  NoiseInterpretation q_interpretation = NoiseInterpretation::kContinuous;
  // P0 weights of eq 19 and e_R = e_r_fraction * initial range guess, or
  // e_r [m] when it is positive (RangeScale).
  double a1 = 1.0;
  double a2 = 2.0;
  double a3 = 2.0;
  double e_r_fraction = 0.5;
  double e_r = 0.0;
  // The filter's own measurement-noise model for R_k (eq 16-17, 28).
  double m0 = 20.0;
  double delta = 0.99;
  double width_of_view_deg = 120.0;
  // How eq 22-23 are integrated.
  PropagatorKind propagator = PropagatorKind::kCvode;
  int rk4_substeps = 1;
  Rk4Covariance rk4_covariance = Rk4Covariance::kTransition;
  CvodeOptions cvode;
  // A range estimate below this is reported as a numerical failure.
  double min_range = 0.1;
  // The key of this track's own random stream (see above; not a field).
  EstimatorRandomKey random_key;

  double width_of_view_rad() const {
    return width_of_view_deg * std::numbers::pi / 180.0;
  }
  // The fields; `when` says when each group's tunables apply (empty:
  // always).
  void DescribeFields(FieldVisitor& v, const SharedBeliefConditions& when);
  // e_R of eq 19 for a track started at `range_guess`.
  double RangeScale(double range_guess) const {
    return e_r > 0.0 ? e_r : e_r_fraction * range_guess;
  }
  // P0 of eq 19 in (r, theta, phi) for e_R = e_r (w_v in radians).
  Eigen::Matrix3d SphericalPrior(double e_r) const;
  // The same prior mapped into Cartesian coordinates at the relative vector
  // `relative` (to first order, J P0 J^T with J of eq 7).
  Eigen::Matrix3d CartesianPrior(const Eigen::Vector3d& relative,
                                 double e_r) const;
};

// The [estimator] section: which registered estimator runs each track, the
// shared beliefs, and the registered estimators' own sections.
struct EstimatorOptions : EstimatorBeliefs {
  // Registered names (see `avoidlab estimators`).
  std::string obstacles = "spherical_ekf";
  std::string destination = "spherical_ekf";
  EstimatorSections sections;

  // Whether the obstacle or the destination track runs estimator `name`.
  bool Uses(std::string_view name) const {
    return obstacles == name || destination == name;
  }
  bool UsesAny(const std::vector<std::string>& names) const;
  // The registered section of struct type Options (e.g. BatchSmootherOptions).
  template <class Options>
  const Options& Section() const {
    return sections.Get<Options>();
  }
  template <class Options>
  Options& Section() {
    return sections.Get<Options>();
  }

  void DescribeFields(FieldVisitor& v);
  // The names are registered ones, then every field's range.
  Status Validate() const;
};

}  // namespace avoidlab
