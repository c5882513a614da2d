#pragma once

// Paired statistics for method comparisons on common random numbers: the
// difference of two success proportions measured on the same runs, and
// Holm's multiplicity adjustment across several comparisons.

#include <vector>

namespace avoidlab {

// Paired proportions on the same runs: a = both succeed, b = only the
// baseline, c = only the variant, d = neither (n = a+b+c+d).
struct PairedCounts {
  long long both = 0;
  long long only_baseline = 0;
  long long only_variant = 0;
  long long neither = 0;
  long long n() const;
};

// Run i of `baseline` pairs with run i of `variant`. Throws
// std::invalid_argument if the sizes differ.
PairedCounts CountPairs(const std::vector<bool>& baseline,
                        const std::vector<bool>& variant);

// Difference variant - baseline of the success proportions, (c - b)/n, with
// Newcombe's (1998) hybrid score interval for paired proportions (his method
// 10; Stat. Med. 17:2635-2650), built from the Wilson score intervals of the
// two marginal proportions and the phi correlation correction. phi uses
// Newcombe's convention: if ad > bc, ad - bc becomes max(ad - bc - n/2, 0);
// phi = 0 when a margin is empty. z = 1.959963984540054 for 95 %.
struct PairedDifference {
  double difference = 0.0;
  double lo = 0.0;
  double hi = 0.0;
};
// Throws std::invalid_argument for negative counts, n = 0 or z <= 0.
PairedDifference NewcombePairedDifference(const PairedCounts& counts,
                                          double z = 1.959963984540054);

// Holm (1979) step-down adjusted p-values, in the input order: sort
// ascending, p_(i) * (m - i + 1) (1-based i), running maximum, capped at 1.
// Throws std::invalid_argument for a p-value outside [0, 1] or NaN.
std::vector<double> HolmAdjust(const std::vector<double>& p_values);

}  // namespace avoidlab
