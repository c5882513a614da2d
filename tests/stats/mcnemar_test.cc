#include "avoidlab/stats/mcnemar.h"

#include <gtest/gtest.h>

namespace avoidlab {
namespace {

TEST(McNemar, ExactPValuesOfKnownCases) {
  // b = 0, c = 5: 2 * 0.5^5.
  EXPECT_DOUBLE_EQ(ExactMcNemarPValue(0, 5), 2.0 / 32.0);
  // b = 1, c = 9: 2 * (1 + 10) / 1024.
  EXPECT_DOUBLE_EQ(ExactMcNemarPValue(1, 9), 22.0 / 1024.0);
  EXPECT_DOUBLE_EQ(ExactMcNemarPValue(9, 1), 22.0 / 1024.0);
  // Balanced discordance: p = 1 (capped), and no discordant runs: 1.
  EXPECT_DOUBLE_EQ(ExactMcNemarPValue(4, 4), 1.0);
  EXPECT_DOUBLE_EQ(ExactMcNemarPValue(0, 0), 1.0);
  // b = 5, c = 25 (n = 30): P(X <= 5) = 174437 / 2^30.
  EXPECT_NEAR(ExactMcNemarPValue(5, 25), 2.0 * 174437.0 / 1073741824.0, 1e-15);
}

TEST(McNemar, CountsOnlyDiscordantPairs) {
  const std::vector<bool> before = {true, true, false, false, true, false};
  const std::vector<bool> after = {true, false, true, true, true, false};
  const McNemarResult r = ExactMcNemar(before, after);
  EXPECT_EQ(r.only_before, 1);
  EXPECT_EQ(r.only_after, 2);
  EXPECT_DOUBLE_EQ(r.p_value, 1.0);  // 2 * 4/8 capped
  EXPECT_THROW(ExactMcNemar({true}, {true, false}), std::invalid_argument);
}

}  // namespace
}  // namespace avoidlab
