// The pre-run's observability weave (guidance/prerun_weave.h) against its
// formula: a_y = A cos(2 pi t / T), nothing along x or z.

#include "avoidlab/guidance/prerun_weave.h"

#include <gtest/gtest.h>

namespace avoidlab {
namespace {

TEST(PrerunWeave, IsTheCosineAcrossThePath) {
  const double A = 2.0, T = 8.0;
  EXPECT_EQ(PrerunWeaveAcceleration(A, T, 0.0), Eigen::Vector3d(0.0, A, 0.0));
  EXPECT_NEAR(PrerunWeaveAcceleration(A, T, T / 4).y(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(PrerunWeaveAcceleration(A, T, T / 2).y(), -A);
  EXPECT_NEAR(PrerunWeaveAcceleration(A, T, T / 6).y(), A * 0.5, 1e-15);
  for (double t : {0.3, 1.7, 5.5}) {
    const Eigen::Vector3d a = PrerunWeaveAcceleration(A, T, t);
    EXPECT_EQ(a.x(), 0.0);
    EXPECT_EQ(a.z(), 0.0);
  }
  EXPECT_EQ(PrerunWeaveAcceleration(0.0, T, 1.0), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace avoidlab
