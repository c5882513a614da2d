// The conformance suite (avoidlab/testing/estimator_conformance.h, the one
// plug-in authors run) over the nine built-in estimators: the traits say
// what the suite needs of each, its native measurement function h(x) and
// the hand-written Jacobians the estimator itself uses.

#include <gtest/gtest.h>

#include <span>
#include <string_view>

#include "avoidlab/estimators/batch_smoother.h"
#include "avoidlab/estimators/cartesian_ekf.h"
#include "avoidlab/estimators/inverse_depth_model.h"
#include "avoidlab/estimators/particle_filter.h"
#include "avoidlab/estimators/range_parameterised_ekf.h"
#include "avoidlab/estimators/relative_ekf.h"
#include "avoidlab/estimators/spherical_model.h"
#include "avoidlab/estimators/unscented_kf.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/testing/estimator_conformance.h"

namespace avoidlab {
namespace {

using testing_support::Matrix23;

struct SphericalEkfTraits {
  using Estimator = SphericalEkf;
  static constexpr std::string_view kName = "spherical_ekf";
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static Eigen::Vector2d Measure(const Eigen::Vector3d& x, const UavState&) {
    return x.tail<2>();  // eq 5
  }
  static Matrix23 MeasurementJacobian(const Eigen::Vector3d&, const UavState&) {
    Matrix23 C;
    C << 0, 1, 0, 0, 0, 1;  // eq 5, C constant
    return C;
  }
  // Hand-written dynamics Jacobian (docs/NOTES.md §5) against central
  // differences.
  static double DynamicsJacobianError(const Eigen::Vector3d& x,
                                      const Eigen::Vector3d& v_rel) {
    const Eigen::Matrix3d A = SphericalDynamicsJacobian(x, v_rel);
    const Eigen::Matrix3d numeric = testing_support::CentralDifferenceJacobian(
        [&](const Eigen::Vector3d& p) {
          return SphericalDynamics<double>(p, v_rel);
        },
        x, testing_support::RelativeSteps(x, 1e-6, 1.0));
    return (A - numeric).norm() / std::max(1e-12, A.norm());
  }
  static Eigen::Vector3d NativeFromSpherical(const Eigen::Vector3d& s,
                                             const UavState&) {
    return s;
  }
  static constexpr bool kExactKalmanStep = true;
  static constexpr bool kLinearisedUpdate = true;
  static constexpr int kSpdRuns = 20;
};

// The iterated EKF is the spherical filter with a different update: its
// iterate re-evaluates R_k at the posterior range, so a single hand-written
// Kalman step matches it only with zero innovation (iterated_ekf_test.cc
// checks its fixed point with a non-zero one).
struct IteratedEkfTraits : SphericalEkfTraits {
  using Estimator = IteratedEkf;
  static constexpr std::string_view kName = "iterated_ekf";
  static constexpr bool kExactKalmanStep = false;
};

struct InverseDepthEkfTraits {
  using Estimator = InverseDepthEkf;
  static constexpr std::string_view kName = "inverse_depth_ekf";
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static Eigen::Vector2d Measure(const Eigen::Vector3d& x, const UavState&) {
    return x.head<2>();  // (theta, phi) of (theta, phi, rho)
  }
  static Matrix23 MeasurementJacobian(const Eigen::Vector3d&, const UavState&) {
    Matrix23 C;
    C << 1, 0, 0, 0, 1, 0;
    return C;
  }
  // InverseDepthDynamicsJacobian against central differences at the
  // inverse-depth state of s.
  static double DynamicsJacobianError(const Eigen::Vector3d& s,
                                      const Eigen::Vector3d& v_rel) {
    const Eigen::Vector3d x = SphericalToInverseDepth(s);
    const Eigen::Matrix3d A = InverseDepthDynamicsJacobian(x, v_rel);
    const Eigen::Matrix3d numeric = testing_support::CentralDifferenceJacobian(
        [&](const Eigen::Vector3d& p) {
          return InverseDepthDynamics<double>(p, v_rel);
        },
        x, testing_support::RelativeSteps(x, 1e-6, 1e-3));
    return (A - numeric).norm() / std::max(1e-12, A.norm());
  }
  static Eigen::Vector3d NativeFromSpherical(const Eigen::Vector3d& s,
                                             const UavState&) {
    return SphericalToInverseDepth(s);
  }
  static constexpr bool kExactKalmanStep = true;
  static constexpr bool kLinearisedUpdate = true;
  static constexpr int kSpdRuns = 20;
};

// The spherical and inverse-depth UKFs measure linearly (C picks the
// angles), so their unscented update is the Kalman update to rounding; the
// models and Jacobians are the EKFs' (the UKFs use only the models).
struct SphericalUkfTraits : SphericalEkfTraits {
  using Estimator = SphericalUkf;
  static constexpr std::string_view kName = "ukf_spherical";
};
struct InverseDepthUkfTraits : InverseDepthEkfTraits {
  using Estimator = InverseDepthUkf;
  static constexpr std::string_view kName = "ukf_inverse_depth";
};

// The Cartesian-position estimators use the shared InertialPositionTraits.
struct CartesianEkfTraits : testing_support::InertialPositionTraits {
  using Estimator = CartesianEkf;
  static constexpr std::string_view kName = "cartesian_ekf";
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static constexpr bool kExactKalmanStep = true;
  static constexpr int kSpdRuns = 20;
};

struct BatchSmootherTraits : testing_support::InertialPositionTraits {
  using Estimator = BatchSmoother;
  static constexpr std::string_view kName = "batch_smoother";
  static EstimatorOptions Options() {
    EstimatorOptions o;
    o.Section<BatchSmootherOptions>().cadence =
        1;  // solve at every update, like a filter
    return o;
  }
  // A batch solve is not a Kalman step; with zero innovation its MAP stays
  // at the prior and its covariance must equal the Kalman posterior
  // (P0^-1 + H^T R^-1 H)^-1 exactly (information form).
  static constexpr bool kExactKalmanStep = false;
  static constexpr int kSpdRuns = 5;  // a solve per step: fewer runs
};

// The Cartesian UKF sends the sigma points through the nonlinear bearing:
// its predicted bearing is their weighted mean, not h at the mean, and its
// update is the unscented one, checked against one written here
// (ukf_test.cc checks that it tends to the EKF's as P shrinks).
struct CartesianUkfTraits : testing_support::InertialPositionTraits {
  using Estimator = CartesianUkf;
  static constexpr std::string_view kName = "ukf_cartesian";
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static constexpr bool kExactKalmanStep = true;  // exact unscented step
  static constexpr bool kLinearisedUpdate = false;
  static constexpr int kSpdRuns = 20;
};

// The bank flies its default N components, with delta = 0.9: R_k of eq 28
// then hardly depends on range beyond 50 m (0.9^50 = 0.5 %). With the
// paper's delta the noise-free check's exact bearings are likeliest for the
// component whose own R_k is the smallest, the nearest, and the weights
// follow the model there rather than the parallax (rp_ekf_test.cc shows
// both). Its innovation and update are moments of N Kalman steps, not one;
// with one component it is one inertial Cartesian EKF (rp_ekf_test.cc
// checks it bit for bit), which the two single-step checks compare with
// the Kalman step written there.
struct RangeParameterisedEkfTraits : testing_support::InertialPositionTraits {
  using Estimator = RangeParameterisedEkf;
  static constexpr std::string_view kName = "rp_ekf";
  static EstimatorOptions Options() {
    EstimatorOptions o;
    o.delta = 0.9;
    return o;
  }
  static EstimatorOptions KalmanStepOptions() {
    EstimatorOptions o = Options();
    o.Section<RangeParameterisedEkfOptions>().components = 1;
    return o;
  }
  static constexpr bool kExactKalmanStep = true;
  static constexpr int kSpdRuns = 20;
};

// The particle filter's state is the inertial position too. Two checks do
// not apply:
// - the single update (kSampled): an update reweights particles, which is
//   no Kalman step for any innovation, not even zero (the weights follow
//   the likelihood's curvature);
// - convergence on noise-free bearings (kNoiseFreeConvergence): its
//   weights are the likelihood with R_k of eq 28 at each particle's own
//   range, normaliser included, and under that model bearings without
//   noise are most likely from a nearby object, where R_k is smallest.
//   After the weave's straight first 10 s the exact posterior's mode is
//   56 m short of the object; the cloud, which follows every intermediate
//   posterior and has no process noise to come back with, is 223 m off
//   and stays there. Even the exact posterior after the weave is 3.0 m off,
//   above the 1 % bound. particle_filter_test.cc checks convergence with
//   parallax against the batch posterior instead, on noisy bearings and on
//   noise-free ones with R_k flat in range.
// Every other check applies as written: its covariance is the particles'
// weighted covariance, its innovation is taken at the weighted mean
// (kLinearisedUpdate), and its re-initialisation translates the draw onto
// the point. The draws come from the default key (seed, run, object) = 0,
// so the checks are deterministic.
struct ParticleFilterTraits : testing_support::InertialPositionTraits {
  using Estimator = ParticleFilter;
  static constexpr std::string_view kName = "particle_filter";
  static EstimatorOptions Options() { return EstimatorOptions{}; }
  static constexpr bool kExactKalmanStep = false;
  static constexpr bool kSampled = true;
  static constexpr bool kNoiseFreeConvergence = false;
  static constexpr int kSpdRuns = 20;
};

// Every built-in is covered above: a new registration without traits here
// fails.
TEST(EstimatorConformance, CoversEveryBuiltinEstimator) {
  constexpr std::array<std::string_view, 10> kCovered = {
      SphericalEkfTraits::kName,          CartesianEkfTraits::kName,
      BatchSmootherTraits::kName,         InverseDepthEkfTraits::kName,
      IteratedEkfTraits::kName,           SphericalUkfTraits::kName,
      InverseDepthUkfTraits::kName,       CartesianUkfTraits::kName,
      RangeParameterisedEkfTraits::kName, ParticleFilterTraits::kName};
  // Moving-state estimators have their own suite
  // (moving_conformance_test.cc).
  constexpr std::array<std::string_view, 5> kMoving = {
      "cv_ekf", "rp_cv_ekf", "cv_ukf", "msc_ekf", "cv_particle_filter"};
  for (const EstimatorRegistration& e : RegisteredEstimators()) {
    const bool moving = e.state == EstimatedState::kPositionVelocity;
    const auto& covered = moving ? std::span<const std::string_view>(kMoving)
                                 : std::span<const std::string_view>(kCovered);
    EXPECT_NE(std::find(covered.begin(), covered.end(), e.name), covered.end())
        << e.name << " has no conformance traits";
    // The registration declares the state its estimators carry.
    const auto estimator = MakeEstimator(e.name, EstimatorOptions{});
    ASSERT_TRUE(estimator) << e.name;
    EXPECT_EQ(estimator->state(), e.state) << e.name;
    EXPECT_EQ(estimator->Native().x.size(), moving ? 6 : 3) << e.name;
    EXPECT_EQ(e.native_components.size(), moving ? 6u : 3u) << e.name;
  }
}

}  // namespace
}  // namespace avoidlab

AVOIDLAB_ESTIMATOR_CONFORMANCE(
    Builtin, avoidlab::SphericalEkfTraits, avoidlab::CartesianEkfTraits,
    avoidlab::BatchSmootherTraits, avoidlab::InverseDepthEkfTraits,
    avoidlab::IteratedEkfTraits, avoidlab::SphericalUkfTraits,
    avoidlab::InverseDepthUkfTraits, avoidlab::CartesianUkfTraits,
    avoidlab::RangeParameterisedEkfTraits, avoidlab::ParticleFilterTraits);
