#include "avoidlab/stats/paired_t.h"

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace avoidlab {

PairedTTest PairedT(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("PairedT: the two samples differ in size");
  }
  if (a.size() < 2) {
    throw std::invalid_argument("PairedT: needs at least two pairs");
  }
  PairedTTest test;
  test.runs = static_cast<long long>(a.size());
  const double n = static_cast<double>(a.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) {
      throw std::invalid_argument("PairedT: a value is not finite");
    }
    sum += a[i] - b[i];
  }
  const double mean = sum / n;
  double squares = 0.0;  // two passes: the differences are often tiny
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = (a[i] - b[i]) - mean;
    squares += e * e;
  }
  test.mean_difference = mean;
  test.standard_error = std::sqrt(squares / (n - 1.0) / n);
  if (!(test.standard_error > 0.0)) {
    const double inf = std::numeric_limits<double>::infinity();
    test.t = mean > 0.0 ? inf : mean < 0.0 ? -inf : 0.0;
    test.p_greater = mean > 0.0 ? 0.0 : 1.0;
    test.p_two_sided = mean != 0.0 ? 0.0 : 1.0;
    return test;
  }
  test.t = mean / test.standard_error;
  const boost::math::students_t student(n - 1.0);
  test.p_greater = boost::math::cdf(boost::math::complement(student, test.t));
  test.p_two_sided = 2.0 * boost::math::cdf(boost::math::complement(
                               student, std::abs(test.t)));
  test.half_width_95 =
      boost::math::quantile(boost::math::complement(student, 0.025)) *
      test.standard_error;
  return test;
}

}  // namespace avoidlab
