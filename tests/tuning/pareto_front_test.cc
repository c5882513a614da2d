// The Pareto front against a hand-drawn set of points.

#include "avoidlab/tuning/pareto_front.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace avoidlab {
namespace {

TEST(ParetoFront, KeepsExactlyThePointsNobodyBeatsEverywhere) {
  // (loss, cost): 0 and 1 trade off, 2 is beaten by 0 on both, 3 equals
  // 1, 4 is beaten by 1 on cost at the same loss, 5 has a NaN cost.
  const std::vector<std::vector<double>> points = {
      {0.1, 5.0}, {0.3, 1.0}, {0.2, 6.0},
      {0.3, 1.0}, {0.3, 2.0}, {0.05, std::nan("")}};
  EXPECT_TRUE(Dominates(points[0], points[2]));
  EXPECT_FALSE(Dominates(points[0], points[1]));
  EXPECT_FALSE(Dominates(points[1], points[3]));  // equal: neither
  EXPECT_TRUE(Dominates(points[1], points[4]));
  EXPECT_FALSE(Dominates(points[0], points[5]));   // 5 is better on loss
  EXPECT_TRUE(Dominates({0.05, 1.0}, points[5]));  // NaN is the worst
  EXPECT_EQ(NonDominated(points), (std::vector<std::size_t>{0, 1, 3, 5}));
}

TEST(ParetoFront, OneCriterionLeavesTheMinimaAndSizesMustAgree) {
  EXPECT_EQ(NonDominated({{3.0}, {1.0}, {2.0}, {1.0}}),
            (std::vector<std::size_t>{1, 3}));
  EXPECT_TRUE(NonDominated({}).empty());
  EXPECT_THROW(NonDominated({{1.0, 2.0}, {1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace avoidlab
