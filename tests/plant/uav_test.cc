#include "avoidlab/plant/uav.h"

#include <gtest/gtest.h>

#include "avoidlab/plant/process_noise.h"

namespace avoidlab {
namespace {

TEST(Uav, ConstantAccelerationIsExact) {
  UavState s;
  s.velocity = {10.0, 1.0, -2.0};
  const Eigen::Vector3d a(0.0, 3.0, -1.0);
  // Two half steps equal one full step (exact kinematics).
  const UavState full = PropagateUav(s, a, 0.2);
  const UavState half = PropagateUav(PropagateUav(s, a, 0.1), a, 0.1);
  EXPECT_NEAR((full.position - half.position).norm(), 0.0, 1e-12);
  EXPECT_NEAR((full.velocity - half.velocity).norm(), 0.0, 1e-12);
  EXPECT_NEAR(full.position.y(), 1.0 * 0.2 + 0.5 * 3.0 * 0.04, 1e-12);
}

TEST(Uav, LimitAccelerationPerAxisAndNoForwardAcceleration) {
  const Eigen::Vector3d limited = LimitAcceleration({5.0, 35.0, -21.0}, 20.0);
  EXPECT_EQ(limited, Eigen::Vector3d(0.0, 20.0, -20.0));
  EXPECT_EQ(LimitAcceleration({0.0, 3.0, -4.0}, 20.0),
            Eigen::Vector3d(0.0, 3.0, -4.0));
}

TEST(ProcessNoise, StepSigmaInterpretations) {
  ProcessNoiseOptions o;
  EXPECT_NEAR(o.StepSigma(0.02).x(), std::sqrt(0.2 * 0.02), 1e-15);
  o.interpretation = NoiseInterpretation::kDiscrete;
  EXPECT_NEAR(o.StepSigma(0.02).y(), std::sqrt(0.025), 1e-15);
  o.enabled = false;
  EXPECT_EQ(o.StepSigma(0.02), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace avoidlab
