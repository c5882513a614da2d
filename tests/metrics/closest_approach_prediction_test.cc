#include "avoidlab/metrics/closest_approach_prediction.h"

#include <gtest/gtest.h>

namespace avoidlab {
namespace {

TEST(ClosestApproachPrediction, StraightLinesMeetAsPredicted) {
  // Closing along x with a 10 m offset in y: 10 s to a 10 m miss.
  const CpaPrediction a =
      PredictCpa(Eigen::Vector3d(100.0, 10.0, 0.0), Eigen::Vector3d(-10, 0, 0));
  EXPECT_DOUBLE_EQ(a.time, 10.0);
  EXPECT_DOUBLE_EQ(a.miss, 10.0);
  // Opening: the closest approach is now.
  const CpaPrediction b =
      PredictCpa(Eigen::Vector3d(100.0, 10.0, 0.0), Eigen::Vector3d(5, 0, 0));
  EXPECT_EQ(b.time, 0.0);
  EXPECT_DOUBLE_EQ(b.miss, Eigen::Vector3d(100.0, 10.0, 0.0).norm());
  // Still relative to each other.
  const CpaPrediction c =
      PredictCpa(Eigen::Vector3d(3.0, 4.0, 0.0), Eigen::Vector3d::Zero());
  EXPECT_EQ(c.time, 0.0);
  EXPECT_DOUBLE_EQ(c.miss, 5.0);
}

// The miss distance |r x w| / |w| of that encounter has the gradient
// (0, 1, 0) in r and (0, |r_x| / |w|, 0) = (0, 10, 0) in w, so its
// variance is P_yy + 100 P_vy + 20 P_y,vy.
TEST(ClosestApproachPrediction, MissVarianceIsTheFirstOrderOne) {
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Zero();
  P.diagonal() << 4.0, 2.0, 3.0, 0.5, 0.25, 0.1;
  P(1, 4) = P(4, 1) = 0.3;
  const double variance = PredictedMissVariance(
      Eigen::Vector3d(100.0, 10.0, 0.0), Eigen::Vector3d(-10, 0, 0), P);
  EXPECT_NEAR(variance, 2.0 + 100.0 * 0.25 + 20.0 * 0.3, 1e-6);
  P(0, 0) = std::nan("");
  EXPECT_TRUE(std::isnan(PredictedMissVariance(
      Eigen::Vector3d(100.0, 10.0, 0.0), Eigen::Vector3d(-10, 0, 0), P)));
}

}  // namespace
}  // namespace avoidlab
