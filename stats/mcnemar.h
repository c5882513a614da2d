#pragma once

// The exact McNemar test of two success indicators on the same runs (the
// tuned filter against the untuned one on paired validation runs): only the
// discordant runs count; under the null hypothesis of no difference each of
// them is equally likely to favour either side.

#include <vector>

namespace avoidlab {

struct McNemarResult {
  long long only_before = 0;  // success before, failure after
  long long only_after = 0;   // success after, failure before
  // Two-sided exact p-value: 2 P(X <= min(b, c)), X ~ Binomial(b + c, 1/2),
  // capped at 1; 1 when there are no discordant runs.
  double p_value = 1.0;
};

McNemarResult ExactMcNemar(const std::vector<bool>& before,
                           const std::vector<bool>& after);
double ExactMcNemarPValue(long long only_before, long long only_after);

}  // namespace avoidlab
