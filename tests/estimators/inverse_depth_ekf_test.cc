// The inverse-depth EKF (theta, phi, rho = 1/r): its model in the CVODE
// layout, the propagators in inverse-depth coordinates against the
// spherical ones (a change of coordinates commutes with eq 22-23), and the
// eq 19 prior and Q mapped by the Jacobian of rho = 1/r. The estimator
// conformance suite covers the rest (Jacobians, SPD, convergence, a
// hand-written Kalman update).

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <memory>
#include <random>

#include "avoidlab/estimators/cvode_propagator.h"
#include "avoidlab/estimators/discrete_propagator.h"
#include "avoidlab/estimators/inverse_depth_model.h"
#include "avoidlab/estimators/propagator_factory.h"
#include "avoidlab/estimators/relative_coordinates.h"
#include "avoidlab/estimators/relative_ekf.h"
#include "avoidlab/estimators/rk4_propagator.h"
#include "avoidlab/testing/central_differences.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using testing_support::Contains;
using testing_support::CovarianceError;
using testing_support::IsSpd;

constexpr RelativeCoordinates kId = RelativeCoordinates::kInverseDepth;

// A spherical covariance with correlations and its inverse-depth image.
Eigen::Matrix3d SphericalCovariance() {
  Eigen::Matrix3d P;
  P << 900.0, 0.8, -0.3,   //
      0.8, 0.004, 0.0005,  //
      -0.3, 0.0005, 0.003;
  return P;
}
Eigen::Matrix3d ToInverseDepthCovariance(const Eigen::Matrix3d& P,
                                         const Eigen::Vector3d& s) {
  const Eigen::Matrix3d G = SphericalToInverseDepthJacobian(s);
  return G * P * G.transpose();
}

TEST(InverseDepthModelTest, IsTheSphericalModelInOtherCoordinates) {
  // rho' = -r'/r^2 and the angle rates are the same functions of the state.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d s(60.0 + 500.0 * (u(rng) + 1.0), 3.0 * u(rng),
                            1.3 * u(rng));
    const Eigen::Vector3d v(20.0 * u(rng), 20.0 * u(rng), 20.0 * u(rng));
    const Eigen::Vector3d fs = SphericalDynamics<double>(s, v);
    const Eigen::Vector3d fi =
        InverseDepthDynamics<double>(SphericalToInverseDepth(s), v);
    EXPECT_NEAR(fi(0), fs(1), 1e-12 * (1.0 + std::abs(fs(1))));
    EXPECT_NEAR(fi(1), fs(2), 1e-12 * (1.0 + std::abs(fs(2))));
    EXPECT_NEAR(fi(2), -fs(0) / (s(0) * s(0)),
                1e-12 * std::abs(fs(0)) / (s(0) * s(0)) + 1e-300);
  }
}

TEST(InverseDepthModelTest, CvodeJointSystemMatchesTheModel) {
  const Eigen::Vector3d x(0.4, -0.2, 1.0 / 350.0);
  const Eigen::Vector3d v(-15.0, 2.0, -1.0);
  const Eigen::Matrix3d P = ToInverseDepthCovariance(
      SphericalCovariance(), InverseDepthToSpherical(x));
  const Eigen::Matrix3d Q = Eigen::Vector3d(1e-4, 2e-4, 1e-12).asDiagonal();
  Eigen::VectorXd y(9);
  y << x, P(0, 0), P(0, 1), P(0, 2), P(1, 1), P(1, 2), P(2, 2);
  const Eigen::VectorXd y_dot =
      CvodeJointRhs(y, v, Q, CvodeCovariance::kSymmetric, kId);
  const Eigen::Vector3d f = InverseDepthDynamics<double>(x, v);
  EXPECT_LT((y_dot.head<3>() - f).norm(), 1e-12 * f.norm());
  const Eigen::Matrix3d A = InverseDepthDynamicsJacobian(x, v);
  const Eigen::Matrix3d P_dot = A * P + P * A.transpose() + Q;
  EXPECT_NEAR(y_dot(3), P_dot(0, 0), 1e-12 * std::abs(P_dot(0, 0)));
  EXPECT_NEAR(y_dot(8), P_dot(2, 2), 1e-12 * std::abs(P_dot(2, 2)) + 1e-30);
  // Newton Jacobian of the joint system against central differences.
  const Eigen::MatrixXd J =
      CvodeJointJacobian(y, v, CvodeCovariance::kSymmetric, kId);
  const Eigen::MatrixXd numeric = testing_support::CentralDifferenceJacobian(
      [&](const Eigen::VectorXd& z) -> Eigen::VectorXd {
        return CvodeJointRhs(z, v, Q, CvodeCovariance::kSymmetric, kId);
      },
      y, testing_support::RelativeSteps(y, 1e-6, 1e-9));
  for (int r = 0; r < 9; ++r) {
    for (int c = 0; c < 9; ++c) {
      EXPECT_NEAR(
          J(r, c), numeric(r, c),
          1e-5 * (std::abs(numeric(r, c)) + 1e-3 * numeric.row(r).norm()) +
              1e-20)
          << "row " << r << " column " << c;
    }
  }
  // Outside the model's domain the right-hand side reports it (NaN).
  Eigen::VectorXd behind = y;
  behind(2) = -1e-3;
  EXPECT_FALSE(CvodeJointRhs(behind, v, Q, CvodeCovariance::kSymmetric, kId)
                   .allFinite());
}

// Eq 22-23 are exact under a change of coordinates: with Q = 0, P(t) in
// inverse depth is G(t) P_s(t) G(t)^T when it starts as G(0) P_s(0) G(0)^T,
// and the states map onto each other. Each propagator must reproduce that
// to its own accuracy over 2 s of accelerated flight at close range.
TEST(InverseDepthPropagationTest, CommutesWithTheSphericalPropagation) {
  struct Case {
    const char* name;
    std::unique_ptr<RelativePropagator> spherical, inverse_depth;
    double tolerance;
  };
  CvodeOptions tight;
  tight.rtol = 1e-11;
  tight.atol = 0.0;
  Case cases[] = {
      {"rk4", std::make_unique<Rk4Propagator>(4),
       std::make_unique<Rk4Propagator>(4, kId), 1e-7},
      {"cvode", std::make_unique<CvodePropagator>(tight),
       std::make_unique<CvodePropagator>(tight, kId), 1e-7},
      // Midpoint-frozen A in two coordinate systems is not the same
      // linearisation: first order in dt, compared loosely.
      {"discrete", std::make_unique<DiscretePropagator>(),
       std::make_unique<DiscretePropagator>(DiscreteScheme::kVanLoan, kId),
       2e-2},
  };
  for (Case& c : cases) {
    Eigen::Vector3d s(180.0, 0.3, -0.1);
    Eigen::Matrix3d Ps = SphericalCovariance();
    Eigen::Vector3d x = SphericalToInverseDepth(s);
    Eigen::Matrix3d Px = ToInverseDepthCovariance(Ps, s);
    UavState uav;
    uav.velocity = {15.0, 0.0, 0.0};
    const Eigen::Vector3d a(0.0, 6.0, -3.0);
    for (int k = 0; k < 100; ++k) {
      const UavMotion m{uav, a, 0.02};
      ASSERT_TRUE(
          c.spherical->Propagate(m, Eigen::Matrix3d::Zero(), s, Ps).ok());
      const Status st =
          c.inverse_depth->Propagate(m, Eigen::Matrix3d::Zero(), x, Px);
      ASSERT_TRUE(st.ok()) << c.name << ": " << st.reason();
      uav = PropagateUav(uav, a, 0.02);
    }
    const Eigen::Vector3d s_of_x = InverseDepthToSpherical(x);
    EXPECT_NEAR(s_of_x(0), s(0), 1e-9 * s(0)) << c.name;
    EXPECT_NEAR(s_of_x(1), s(1), 1e-9) << c.name;
    EXPECT_NEAR(s_of_x(2), s(2), 1e-9) << c.name;
    EXPECT_LT(CovarianceError(Px, ToInverseDepthCovariance(Ps, s)), c.tolerance)
        << c.name;
    EXPECT_TRUE(IsSpd(Px)) << c.name;
  }
}

TEST(InverseDepthPropagationTest, NonPositiveDepthIsAStatus) {
  UavState uav;
  uav.velocity = {15.0, 0.0, 0.0};
  const UavMotion m{uav, Eigen::Vector3d::Zero(), 0.02};
  for (PropagatorKind kind : {PropagatorKind::kRk4, PropagatorKind::kCvode,
                              PropagatorKind::kDiscrete}) {
    EstimatorOptions o;
    o.propagator = kind;
    auto p = MakeRelativePropagator(o, kId);
    Eigen::Vector3d x(0.1, 0.0, -1e-3);
    Eigen::Matrix3d P = Eigen::Matrix3d::Identity() * 1e-6;
    const Status s = p->Propagate(m, Eigen::Matrix3d::Zero(), x, P);
    EXPECT_FALSE(s.ok()) << static_cast<int>(kind);
    EXPECT_EQ(s.code(), FailureCode::kPropagator) << s.reason();
  }
}

TEST(InverseDepthEkfTest, PriorIsEq19MappedToInverseDepth) {
  EstimatorOptions o;
  InverseDepthEkf ekf(o);
  ASSERT_TRUE(ekf.Initialize(UavState{}, {0.3, -0.2}, 400.0).ok());
  const NativeEstimate n = ekf.Native();
  EXPECT_DOUBLE_EQ(n.x(0), 0.3);
  EXPECT_DOUBLE_EQ(n.x(1), -0.2);
  EXPECT_DOUBLE_EQ(n.x(2), 1.0 / 400.0);
  const Eigen::Matrix3d P0 = o.SphericalPrior(o.e_r_fraction * 400.0);
  // var(rho) = a1 e_R^2 / r^4 = a1 e_r_fraction^2 rho^2: the one-sigma
  // interval of rho reaches rho = 0 (infinitely far) at e_r_fraction = 1.
  EXPECT_NEAR(n.P(2, 2),
              o.a1 * o.e_r_fraction * o.e_r_fraction / (400.0 * 400.0),
              1e-15 * n.P(2, 2));
  EXPECT_DOUBLE_EQ(n.P(0, 0), P0(1, 1));
  EXPECT_DOUBLE_EQ(n.P(1, 1), P0(2, 2));
  EXPECT_EQ(n.P(0, 2), 0.0);
  EXPECT_EQ(n.angle[0], true);
  EXPECT_EQ(n.angle[2], false);
  // The inertial covariance is the same prior seen in Cartesian axes.
  const Eigen::Matrix3d expected = o.CartesianPrior(
      SphericalToCartesian<double>(Eigen::Vector3d(400.0, 0.3, -0.2)),
      o.e_r_fraction * 400.0);
  EXPECT_LT((ekf.InertialCovariance(UavState{}) - expected).norm(),
            1e-9 * expected.norm());
}

TEST(InverseDepthEkfTest, DiscreteQIsTheSphericalQMapped) {
  // With no motion the propagation is the identity: P grows by Q mapped at
  // the interval's start, var(rho) by q_range / r^4.
  EstimatorOptions o;
  o.q_interpretation = NoiseInterpretation::kDiscrete;
  o.propagator = PropagatorKind::kDiscrete;
  InverseDepthEkf ekf(o);
  UavState uav;  // at rest
  ASSERT_TRUE(ekf.Initialize(uav, {0.0, 0.0}, 200.0).ok());
  const Eigen::Matrix3d before = ekf.Native().P;
  ASSERT_TRUE(ekf.Predict({uav, Eigen::Vector3d::Zero(), 0.02}).ok());
  const Eigen::Matrix3d grown = ekf.Native().P - before;
  EXPECT_NEAR(grown(0, 0), o.q_azimuth, 1e-12 * o.q_azimuth);
  EXPECT_NEAR(grown(1, 1), o.q_elevation, 1e-12 * o.q_elevation);
  EXPECT_NEAR(grown(2, 2), o.q_range / std::pow(200.0, 4),
              1e-9 * o.q_range / std::pow(200.0, 4));
}

TEST(InverseDepthEkfTest, ReportsItsNameInFailures) {
  EstimatorOptions o;
  InverseDepthEkf ekf(o);
  EXPECT_EQ(ekf.name(), "inverse_depth_ekf");
  const Status s = ekf.Initialize(UavState{}, {0.0, 0.0}, 0.01);
  EXPECT_EQ(s.code(), FailureCode::kRangeBelowMinimum);
  EXPECT_TRUE(Contains(s.reason(), "inverse_depth_ekf: range guess"));
  ASSERT_TRUE(ekf.Initialize(UavState{}, {0.0, 0.0}, 100.0).ok());
  const Status r = ekf.Reinitialize(UavState{}, Eigen::Vector3d(0.05, 0, 0));
  EXPECT_EQ(r.code(), FailureCode::kRangeBelowMinimum) << r.reason();
}

}  // namespace
}  // namespace avoidlab
