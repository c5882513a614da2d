#include "avoidlab/stats/chi_square_band.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <stdexcept>

namespace avoidlab {

bool ChiSquareBand::Contains(double average) const {
  return lo <= average && average <= hi;
}

double ChiSquareQuantile(double dof, double p) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw std::invalid_argument("ChiSquareQuantile: dof must be > 0");
  }
  if (!(p >= 0.0 && p < 1.0)) {
    throw std::invalid_argument("ChiSquareQuantile: p must be in [0, 1)");
  }
  return boost::math::quantile(boost::math::chi_squared(dof), p);
}

ChiSquareBand AverageChiSquareBand(int dof, long long samples,
                                   double confidence) {
  if (dof < 1) {
    throw std::invalid_argument("AverageChiSquareBand: dof must be >= 1");
  }
  if (samples < 1) {
    throw std::invalid_argument("AverageChiSquareBand: samples must be >= 1");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument(
        "AverageChiSquareBand: confidence must be in (0, 1)");
  }
  // The sum of the samples is chi-square(dof * samples).
  const double n = static_cast<double>(samples);
  const double total_dof = static_cast<double>(dof) * n;
  const double alpha = 1.0 - confidence;
  ChiSquareBand band;
  band.lo = ChiSquareQuantile(total_dof, 0.5 * alpha) / n;
  band.hi = ChiSquareQuantile(total_dof, 1.0 - 0.5 * alpha) / n;
  return band;
}

}  // namespace avoidlab
