#include "avoidlab/plant/object_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>

namespace avoidlab {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// The stacked per-axis state [p; v] as Transition and Noise order it.
Vector6 Stack(const Eigen::Vector3d& p, const Eigen::Vector3d& v) {
  Vector6 x;
  x << p, v;
  return x;
}

TEST(ObjectMotion, StaticNeverMoves) {
  const ObjectMotionModel still;
  Eigen::Vector3d p(1.0, 2.0, 3.0), v(4.0, 5.0, 6.0);
  still.Advance(0.5, Vector6::Constant(1.0), p, v);
  EXPECT_EQ(p, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(v, Eigen::Vector3d(4.0, 5.0, 6.0));
  EXPECT_EQ(still.Transition(0.5), Matrix6::Identity());
  EXPECT_EQ(still.Noise(0.5), Matrix6::Zero());
}

// Constant velocity: after n steps of dt the object is at p0 + v n dt, to
// rounding, whatever the noise draws (which it ignores).
TEST(ObjectMotion, ConstantVelocityIsPropagatedExactly) {
  const ObjectMotionModel cv{ObjectMotion::kConstantVelocity, 7.0};
  const Eigen::Vector3d p0(850.0, 4920.0, -3.0), v0(-1.575, -1.3216, 0.25);
  Eigen::Vector3d p = p0, v = v0;
  const double dt = 0.02;
  const int n = 15000;
  for (int k = 0; k < n; ++k) cv.Advance(dt, Vector6::Constant(3.0), p, v);
  EXPECT_EQ(v, v0);
  const Eigen::Vector3d exact = p0 + v0 * (n * dt);
  EXPECT_LT((p - exact).norm(), 1e-9 * exact.norm()) << (p - exact).transpose();
  // One step is F x exactly.
  Eigen::Vector3d p1 = p0, v1 = v0;
  cv.Advance(60.0, Vector6::Zero(), p1, v1);
  EXPECT_EQ(Stack(p1, v1), cv.Transition(60.0) * Stack(p0, v0));
}

// Nearly constant velocity: a step is F x + L n with L L^T = Q(dt) of the
// white-acceleration model, per axis q [dt^3/3 dt^2/2; dt^2/2 dt].
TEST(ObjectMotion, NearlyConstantVelocityNoiseHasTheExactCovariance) {
  const double q = 9e-6, dt = 60.0;
  const ObjectMotionModel ncv{ObjectMotion::kNearlyConstantVelocity, q};
  const Matrix6 Q = ncv.Noise(dt);
  EXPECT_NEAR(Q(0, 0), q * dt * dt * dt / 3.0, 1e-15);
  EXPECT_NEAR(Q(0, 3), q * dt * dt / 2.0, 1e-15);
  EXPECT_NEAR(Q(3, 3), q * dt, 1e-15);
  EXPECT_EQ(Q(0, 1), 0.0);
  // The map n -> (x' - F x), column by column, is L in the state's order.
  Matrix6 L;
  const Eigen::Vector3d p0(10.0, -20.0, 5.0), v0(1.0, 2.0, -0.5);
  for (int i = 0; i < 6; ++i) {
    Eigen::Vector3d p = p0, v = v0;
    ncv.Advance(dt, Vector6::Unit(i), p, v);
    L.col(i) = Stack(p, v) - ncv.Transition(dt) * Stack(p0, v0);
  }
  const Matrix6 LLt = L * L.transpose();
  EXPECT_LT((LLt - Q).norm(), 1e-12 * Q.norm()) << LLt << "\n\n" << Q;
}

// The draws: six independent standard normals per (object, step), the
// same for the same key, other for another object or step.
TEST(ObjectMotion, NormalsAreKeyedByObjectAndStep) {
  const RandomStreams streams(3, 7);
  const Vector6 a = ObjectMotionNormals(streams, 0, 12);
  EXPECT_EQ(a, ObjectMotionNormals(RandomStreams(3, 7), 0, 12));
  EXPECT_NE(a, ObjectMotionNormals(streams, 1, 12));
  EXPECT_NE(a, ObjectMotionNormals(streams, 0, 13));
  // They come from a stream of their own, not the camera's.
  EXPECT_NE(a(0), streams.Normal(Stream::kMeasurementNoise, 0, 12, 0));
  // Mean and variance over 20000 draws: within 4.5 standard errors.
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const Vector6 x = ObjectMotionNormals(streams, 2, k);
    sum += x.sum();
    sum2 += x.squaredNorm();
  }
  const double m = 6.0 * n;
  EXPECT_NEAR(sum / m, 0.0, 4.5 / std::sqrt(m));
  EXPECT_NEAR(sum2 / m, 1.0, 4.5 * std::sqrt(2.0 / m));
}

}  // namespace
}  // namespace avoidlab
