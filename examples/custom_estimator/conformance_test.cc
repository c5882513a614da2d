// avoidlab's estimator conformance suite on the pseudo-linear estimator,
// plus one property of its own.

#include <avoidlab/estimators/estimator_registry.h>
#include <avoidlab/testing/estimator_conformance.h>
#include <gtest/gtest.h>

#include "pseudo_linear_estimator.h"
#include "pseudo_linear_registration.h"

namespace pseudo_linear {
namespace {

// Registered before any test runs (the suite looks it up by name).
const bool kRegistered = [] {
  const avoidlab::Status s =
      avoidlab::RegisterEstimator(PseudoLinearRegistration());
  if (!s.ok()) throw std::logic_error(s.reason());
  return true;
}();

struct PseudoLinearTraits : avoidlab::testing_support::InertialPositionTraits {
  using Estimator = PseudoLinearEstimator;
  static constexpr std::string_view kName = "pseudo_linear";
  static avoidlab::EstimatorOptions Options() { return {}; }
  // An information-form update with the equations of the measured bearing:
  // it equals the Kalman step written by the suite only with a zero
  // innovation (then exactly: the weights are H^T R^-1 H).
  static constexpr bool kExactKalmanStep = false;
  static constexpr int kSpdRuns = 20;
};

// Forgetting scales Lambda and eta alike: the estimate stays, P grows.
TEST(PseudoLinear, ForgettingKeepsTheEstimateAndWidensP) {
  avoidlab::EstimatorOptions options;
  options.Section<PseudoLinearOptions>().half_life = 2.0;
  auto e = avoidlab::MakeEstimator("pseudo_linear", options);
  ASSERT_NE(e, nullptr);
  avoidlab::UavState uav;
  ASSERT_TRUE(e->Initialize(uav, {0.3, 0.1}, 300.0).ok());
  const Eigen::Vector3d p = e->InertialPosition(uav);
  const Eigen::Matrix3d P = e->InertialCovariance(uav);
  ASSERT_TRUE(e->Predict({uav, Eigen::Vector3d::Zero(), 2.0}).ok());
  EXPECT_LT((e->InertialPosition(uav) - p).norm(), 1e-9 * p.norm());
  EXPECT_NEAR(e->InertialCovariance(uav).trace(), 2.0 * P.trace(),
              1e-9 * P.trace());
}

}  // namespace
}  // namespace pseudo_linear

AVOIDLAB_ESTIMATOR_CONFORMANCE(Plugin, pseudo_linear::PseudoLinearTraits);
