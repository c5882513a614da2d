// The spherical model (eq 8-11), its Jacobian (docs/NOTES.md §5) and the RK4
// propagator of eq 22-23, checked against independent references.

#include "avoidlab/estimators/spherical_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <random>

#include "avoidlab/estimators/rk4_propagator.h"
#include "avoidlab/plant/spherical.h"
#include "avoidlab/testing/central_differences.h"
#include "tests/estimators/estimator_test_support.h"

namespace avoidlab {
namespace {

using testing_support::CloseManoeuvre;
using testing_support::SomeCovariance;

struct Sample {
  Eigen::Vector3d x;      // (r, theta, phi)
  Eigen::Vector3d v_rel;  // (u_r, v_r, w_r)
};

// Random points away from the elevation singularity |phi| = pi/2 and the
// azimuth wrap at +-pi, so finite differences stay smooth.
Sample RandomSample(std::mt19937& rng) {
  std::uniform_real_distribution<double> range(5.0, 500.0);
  std::uniform_real_distribution<double> azimuth(-2.8, 2.8);
  std::uniform_real_distribution<double> elevation(-1.2, 1.2);
  std::uniform_real_distribution<double> speed(-20.0, 20.0);
  Sample s;
  s.x = Eigen::Vector3d(range(rng), azimuth(rng), elevation(rng));
  s.v_rel = Eigen::Vector3d(speed(rng), speed(rng), speed(rng));
  return s;
}

TEST(SphericalDynamicsTest, MatchesTimeDerivativeOfCartesianMotion) {
  // eq 8-10 are the time derivative of eq 6 along X_r(t) = X_r0 + v_rel t.
  std::mt19937 rng(11);
  constexpr double h = 1e-5;  // s
  for (int trial = 0; trial < 500; ++trial) {
    const Sample s = RandomSample(rng);
    const Eigen::Vector3d c0 = SphericalToCartesian<double>(s.x);
    const Eigen::Vector3d plus =
        CartesianToSpherical<double>(Eigen::Vector3d(c0 + s.v_rel * h));
    const Eigen::Vector3d minus =
        CartesianToSpherical<double>(Eigen::Vector3d(c0 - s.v_rel * h));
    const Eigen::Vector3d numeric = (plus - minus) / (2.0 * h);
    const Eigen::Vector3d f = SphericalDynamics<double>(s.x, s.v_rel);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(f(i), numeric(i), 1e-6 * (1.0 + std::abs(numeric(i))))
          << "row " << i << " trial " << trial << " x " << s.x.transpose();
    }
  }
}

TEST(SphericalDynamicsTest, JacobianMatchesCentralDifferences) {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 500; ++trial) {
    const Sample s = RandomSample(rng);
    const Eigen::Matrix3d A = SphericalDynamicsJacobian(s.x, s.v_rel);
    const Eigen::Matrix3d numeric = testing_support::CentralDifferenceJacobian(
        [&](const Eigen::Vector3d& x) {
          return SphericalDynamics<double>(x, s.v_rel);
        },
        s.x, Eigen::Vector3d(1e-5 * s.x(0), 1e-5, 1e-5));
    const double scale = 1.0 + A.cwiseAbs().maxCoeff();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        EXPECT_NEAR(A(i, j), numeric(i, j), 1e-7 * scale)
            << "A(" << i << "," << j << ") trial " << trial;
      }
    }
  }
}

double RelativeError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return (a - b).norm() / b.norm();
}

TEST(Rk4PropagatorTest, HalvingTheStepBarelyChangesCovarianceAt10m) {
  const Eigen::Vector3d x0(10.0, 0.3, -0.1);
  const Eigen::Matrix3d Q_c = Eigen::Vector3d(0.2, 0.025, 0.025).asDiagonal();
  const UavMotion motion = CloseManoeuvre(0.02);
  Eigen::Matrix3d P_by[3];
  const int substeps[3] = {1, 2, 64};
  for (int i = 0; i < 3; ++i) {
    Rk4Propagator rk4(substeps[i]);
    Eigen::Vector3d x = x0;
    P_by[i] = SomeCovariance();
    ASSERT_TRUE(rk4.Propagate(motion, Q_c, x, P_by[i]).ok());
    EXPECT_EQ(P_by[i], P_by[i].transpose()) << substeps[i] << " substeps";
  }
  EXPECT_LT(RelativeError(P_by[0], P_by[2]), 1e-3);
  EXPECT_LT(RelativeError(P_by[1], P_by[2]), 1e-3);
  // And the error shrinks with the step (a fourth-order method: ~16x).
  EXPECT_LT(RelativeError(P_by[1], P_by[2]), RelativeError(P_by[0], P_by[2]));
}

TEST(Rk4PropagatorTest, ConvergesAtFourthOrder) {
  // A step long enough for the truncation error to dominate rounding.
  const Eigen::Vector3d x0(10.0, 0.3, -0.1);
  const Eigen::Matrix3d Q_c = Eigen::Vector3d(0.2, 0.025, 0.025).asDiagonal();
  const UavMotion motion = CloseManoeuvre(0.2);
  auto run = [&](int substeps) {
    Rk4Propagator rk4(substeps);
    Eigen::Vector3d x = x0;
    Eigen::Matrix3d P = SomeCovariance();
    EXPECT_TRUE(rk4.Propagate(motion, Q_c, x, P).ok());
    return P;
  };
  const Eigen::Matrix3d reference = run(256);
  const double e1 = RelativeError(run(4), reference);
  const double e2 = RelativeError(run(8), reference);
  EXPECT_GT(e1 / e2, 12.0) << "e1 " << e1 << " e2 " << e2;
  EXPECT_LT(e1 / e2, 20.0) << "e1 " << e1 << " e2 " << e2;
}

// The exact relative motion under a constant acceleration, in spherical
// coordinates: X_r(t) = X_r0 - (V t + a t^2 / 2) (eq 1-2).
Eigen::Vector3d ExactFlow(const Eigen::Vector3d& x0, const UavMotion& m) {
  const double t = m.dt;
  const Eigen::Vector3d c = SphericalToCartesian<double>(x0) -
                            m.start.velocity * t - 0.5 * m.acceleration * t * t;
  return CartesianToSpherical<double>(c);
}

TEST(Rk4PropagatorTest, StateMatchesExactRelativeMotion) {
  const Eigen::Vector3d x0(10.0, 0.3, -0.1);
  const UavMotion motion = CloseManoeuvre(0.02);
  Rk4Propagator rk4(1);
  Eigen::Vector3d x = x0;
  Eigen::Matrix3d P = SomeCovariance();
  ASSERT_TRUE(rk4.Propagate(motion, Eigen::Matrix3d::Zero(), x, P).ok());
  const Eigen::Vector3d exact = ExactFlow(x0, motion);
  EXPECT_NEAR(x(0), exact(0), 1e-8 * exact(0));
  EXPECT_NEAR(x(1), exact(1), 1e-9);
  EXPECT_NEAR(x(2), exact(2), 1e-9);
}

TEST(Rk4PropagatorTest, CovarianceMatchesLinearisedExactFlowWithoutQ) {
  // With Q = 0, eq 23 transports P by the flow's sensitivity:
  // P(t) = Phi P0 Phi^T with Phi = d x(t) / d x0 (by central differences of
  // the exact flow).
  const Eigen::Vector3d x0(10.0, 0.3, -0.1);
  const UavMotion motion = CloseManoeuvre(0.02);
  const Eigen::Matrix3d Phi = testing_support::CentralDifferenceJacobian(
      [&](const Eigen::Vector3d& x) { return ExactFlow(x, motion); }, x0,
      Eigen::Vector3d(1e-6 * x0(0), 1e-6, 1e-6));
  const Eigen::Matrix3d P0 = SomeCovariance();
  const Eigen::Matrix3d expected = Phi * P0 * Phi.transpose();
  Rk4Propagator rk4(1);
  Eigen::Vector3d x = x0;
  Eigen::Matrix3d P = P0;
  ASSERT_TRUE(rk4.Propagate(motion, Eigen::Matrix3d::Zero(), x, P).ok());
  EXPECT_LT(RelativeError(P, expected), 1e-7);
}

TEST(Rk4PropagatorTest, ZeroIntervalChangesNothing) {
  Eigen::Vector3d x(50.0, 0.2, 0.1);
  const Eigen::Vector3d x0 = x;
  Eigen::Matrix3d P = SomeCovariance();
  const Eigen::Matrix3d P0 = P;
  Rk4Propagator rk4(3);
  ASSERT_TRUE(
      rk4.Propagate(CloseManoeuvre(0.0), Eigen::Matrix3d::Identity(), x, P)
          .ok());
  EXPECT_EQ(x, x0);
  EXPECT_EQ(P, P0);
}

TEST(Rk4PropagatorTest, FlyingThroughTheObjectIsAnError) {
  // r' = -15 head on: r goes from 0.5 m to -1 m over 0.1 s.
  UavMotion motion;
  motion.start.velocity = Eigen::Vector3d(15.0, 0.0, 0.0);
  motion.dt = 0.1;
  Eigen::Vector3d x(0.5, 0.0, 0.0);
  Eigen::Matrix3d P = SomeCovariance();
  Rk4Propagator rk4(1);
  const Status s = rk4.Propagate(motion, Eigen::Matrix3d::Zero(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.reason().find("rk4"), std::string::npos) << s.reason();
}

TEST(Rk4PropagatorTest, NonFiniteStateIsAnError) {
  UavMotion motion = CloseManoeuvre(0.02);
  Eigen::Vector3d x(50.0, 0.2, std::nan(""));
  Eigen::Matrix3d P = SomeCovariance();
  Rk4Propagator rk4(1);
  const Status s = rk4.Propagate(motion, Eigen::Matrix3d::Zero(), x, P);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.reason(), "rk4: non-finite state");
}

}  // namespace
}  // namespace avoidlab
