#include "avoidlab/association/ospa.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "avoidlab/association/optimal_assignment.h"

namespace avoidlab {

OspaParts Ospa(std::span<const Eigen::Vector3d> x,
               std::span<const Eigen::Vector3d> y, double cutoff_c,
               double order_p) {
  if (!(cutoff_c > 0.0)) {
    throw std::invalid_argument("Ospa: the cutoff must be > 0");
  }
  if (!(order_p >= 1.0) || !std::isfinite(order_p)) {
    throw std::invalid_argument("Ospa: the order must be finite and >= 1");
  }
  if (x.empty() && y.empty()) return {};
  // m = |small| <= n = |large|: the metric is symmetric.
  const std::span<const Eigen::Vector3d> small = x.size() <= y.size() ? x : y;
  const std::span<const Eigen::Vector3d> large = x.size() <= y.size() ? y : x;
  if (small.empty()) return {cutoff_c, 0.0, cutoff_c};

  const double c_p = std::pow(cutoff_c, order_p);
  const Eigen::Index m = static_cast<Eigen::Index>(small.size());
  const Eigen::Index n = static_cast<Eigen::Index>(large.size());
  // cost(i, j) = min(d(x_i, y_j), c)^p; written as d < c ? d : c so that a
  // NaN distance takes the cutoff.
  Eigen::MatrixXd cost(m, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = 0; i < m; ++i) {
      const double d = (small[i] - large[j]).norm();
      cost(i, j) = std::pow(d < cutoff_c ? d : cutoff_c, order_p);
    }
  }
  // Every entry is <= c^p < unassigned cost, and m <= n, so every row of
  // the optimum is assigned (+infinity, when c^p overflows, also assigns as
  // many rows as there are: OptimalAssignment's cardinality-first rule).
  const std::vector<int> pairing = OptimalAssignment(cost, 2.0 * c_p + 1.0);

  double localisation_sum = 0.0;
  for (Eigen::Index i = 0; i < m; ++i) {
    const int j = pairing[static_cast<size_t>(i)];
    localisation_sum += j >= 0 ? cost(i, j) : c_p;  // -1 does not occur
  }
  // c^p (n - m), written so that c = infinity with n = m gives 0, not NaN.
  const double cardinality_sum =
      n == m ? 0.0 : c_p * static_cast<double>(n - m);
  const double inverse_n = 1.0 / static_cast<double>(n);
  const double inverse_p = 1.0 / order_p;
  return {std::pow((localisation_sum + cardinality_sum) * inverse_n, inverse_p),
          std::pow(localisation_sum * inverse_n, inverse_p),
          std::pow(cardinality_sum * inverse_n, inverse_p)};
}

double OspaDistance(std::span<const Eigen::Vector3d> x,
                    std::span<const Eigen::Vector3d> y, double cutoff_c,
                    double order_p) {
  return Ospa(x, y, cutoff_c, order_p).distance;
}

}  // namespace avoidlab
