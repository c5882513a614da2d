#pragma once

// The paired t-test on per-run values measured on the same runs (common
// random numbers): run i of `a` pairs with run i of `b`. Tuning races a
// candidate's per-run losses against the incumbent's with it, and compares
// two tuned points' per-run validation losses. The losses are bounded, so
// the mean difference is close to normal for the run counts a study uses
// (100 or more), whatever the losses' own distribution; the test needs no
// more than that.

#include <span>

namespace avoidlab {

struct PairedTTest {
  long long runs = 0;
  double mean_difference = 0.0;  // mean of a_i - b_i
  double standard_error = 0.0;   // sample sd of the differences / sqrt(n)
  double t = 0.0;                // mean / standard error (+-inf when it is 0)
  // One-sided p-value of "a is larger on average" (H0: mean difference <= 0),
  // from Student's t with n - 1 degrees of freedom. With every difference
  // equal: 0 if they are positive, 1 otherwise.
  double p_greater = 1.0;
  // Two-sided p-value of "the means differ".
  double p_two_sided = 1.0;
  // Half the width of the two-sided 95 % confidence interval of the mean
  // difference (Student's t with n - 1 degrees of freedom).
  double half_width_95 = 0.0;
};

// Throws std::invalid_argument when the sizes differ, n < 2 or a value is
// not finite.
PairedTTest PairedT(std::span<const double> a, std::span<const double> b);

}  // namespace avoidlab
