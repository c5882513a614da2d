#pragma once

// The filters' own beliefs and settings, the [estimator] config section.
// These are the filter's copies: tuning changes these, never the world's
// camera or process noise. The shared beliefs (P0 weights, e_R, the R_k
// model) serve every estimator; Q and the propagator are the spherical
// EKF's; the sub-sections belong to one estimator each.

#include <Eigen/Core>
#include <array>
#include <numbers>
#include <string_view>

#include "common/fields.h"
#include "estimators/batch_smoother_options.h"
#include "estimators/cartesian_ekf_options.h"
#include "estimators/cvode_options.h"
#include "estimators/iterated_ekf_options.h"
#include "estimators/ukf_options.h"
#include "plant/process_noise.h"

namespace avoidlab {

// Registry names of the estimators.
enum class EstimatorKind {
  kSphericalEkf = 0,
  kCartesianEkf = 1,
  kBatchSmoother = 2,
  kInverseDepthEkf = 3,
  kIteratedEkf = 4,
  kSphericalUkf = 5,
  kInverseDepthUkf = 6,
  kCartesianUkf = 7
};
inline constexpr std::array<std::string_view, 8> kEstimatorNames = {
    "spherical_ekf", "cartesian_ekf", "batch_smoother",    "inverse_depth_ekf",
    "iterated_ekf",  "ukf_spherical", "ukf_inverse_depth", "ukf_cartesian"};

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

// The filter's beliefs. They are the filter's own copies: tuning changes
// these, never the world's camera or process noise.
struct EstimatorOptions {
  // Which estimator runs the obstacle tracks and the destination track.
  EstimatorKind obstacles = EstimatorKind::kSphericalEkf;
  EstimatorKind destination = EstimatorKind::kSphericalEkf;

  // Q of eq 30 (range, azimuth, elevation); the inverse-depth filters map
  // it into their coordinates.
  double q_range = 0.2;        // m^2/s (continuous) or m^2 per step
  double q_azimuth = 0.025;    // rad^2/s or rad^2 per step
  double q_elevation = 0.025;  // rad^2/s or rad^2 per step
  NoiseInterpretation q_interpretation = NoiseInterpretation::kContinuous;
  // P0 weights of eq 19 and e_R = e_r_fraction * initial range guess.
  double a1 = 1.0;
  double a2 = 2.0;
  double a3 = 2.0;
  double e_r_fraction = 0.5;
  // The filter's own measurement-noise model for R_k (eq 16-17, 28).
  double m0 = 20.0;
  double delta = 0.99;
  double width_of_view_deg = 120.0;
  // How eq 22-23 are integrated.
  PropagatorKind propagator = PropagatorKind::kCvode;
  int rk4_substeps = 1;
  Rk4Covariance rk4_covariance = Rk4Covariance::kTransition;
  // A range estimate below this is reported as a numerical failure.
  double min_range = 0.1;

  // Whether the obstacle or the destination track uses `kind`.
  bool Uses(EstimatorKind kind) const {
    return obstacles == kind || destination == kind;
  }
  // Whether a track uses an EKF with the propagator (spherical, inverse
  // depth or iterated).
  bool UsesPropagator() const {
    return Uses(EstimatorKind::kSphericalEkf) ||
           Uses(EstimatorKind::kInverseDepthEkf) ||
           Uses(EstimatorKind::kIteratedEkf);
  }
  // Whether a track uses Q of eq 30 (the EKFs with the propagator and the
  // spherical and inverse-depth UKFs).
  bool UsesSphericalQ() const {
    return UsesPropagator() || Uses(EstimatorKind::kSphericalUkf) ||
           Uses(EstimatorKind::kInverseDepthUkf);
  }
  bool UsesUkf() const {
    return Uses(EstimatorKind::kSphericalUkf) ||
           Uses(EstimatorKind::kInverseDepthUkf) ||
           Uses(EstimatorKind::kCartesianUkf);
  }
  double width_of_view_rad() const {
    return width_of_view_deg * std::numbers::pi / 180.0;
  }
  // Options of the individual estimators and propagators.
  CvodeOptions cvode;
  CartesianEkfOptions cartesian;
  IteratedEkfOptions iterated;
  BatchSmootherOptions smoother;
  UkfOptions ukf;

  // P0 of eq 19 in (r, theta, phi) for e_R = e_r (w_v in radians).
  Eigen::Matrix3d SphericalPrior(double e_r) const;
  // The same prior mapped into Cartesian coordinates at the relative vector
  // `relative` (to first order, J P0 J^T with J of eq 7).
  Eigen::Matrix3d CartesianPrior(const Eigen::Vector3d& relative,
                                 double e_r) const;

  void DescribeFields(FieldVisitor& v);
  Status Validate() const { return CheckOptionFields(*this, "estimator"); }
};

}  // namespace avoidlab
