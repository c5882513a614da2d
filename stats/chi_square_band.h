#pragma once

// Chi-square acceptance bands for filter consistency tests: the average
// NEES (ANEES) or NIS (ANIS) over independent Monte Carlo runs.

namespace avoidlab {

// Two-sided (1 - alpha) acceptance band of the average of `samples`
// independent chi-square(dof) statistics (ANEES with dof = state dimension,
// ANIS with dof = measurement dimension): [q(alpha/2), q(1 - alpha/2)] of
// chi-square(dof * samples), divided by samples.
struct ChiSquareBand {
  double lo = 0.0;
  double hi = 0.0;
  // lo <= average <= hi.
  bool Contains(double average) const;
};

// Throws std::invalid_argument for dof < 1, samples < 1 or confidence
// outside (0, 1).
ChiSquareBand AverageChiSquareBand(int dof, long long samples,
                                   double confidence = 0.95);

// Quantile of chi-square(dof) at probability p (thin wrapper, for tests and
// reports). Throws std::invalid_argument for dof <= 0 or p outside [0, 1).
double ChiSquareQuantile(double dof, double p);

}  // namespace avoidlab
