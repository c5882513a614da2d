#include "avoidlab/metrics/closest_approach_prediction.h"

#include <algorithm>
#include <cmath>

#include "avoidlab/common/not_a_number.h"

namespace avoidlab {

double PredictedMissVariance(const Eigen::Vector3d& r, const Eigen::Vector3d& w,
                             const Eigen::Matrix<double, 6, 6>& P) {
  if (!P.allFinite()) return kNaN;
  Eigen::Matrix<double, 6, 1> x;
  x << r, w;
  Eigen::Matrix<double, 6, 1> g;
  for (int i = 0; i < 6; ++i) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(i)));
    Eigen::Matrix<double, 6, 1> plus = x, minus = x;
    plus(i) += h;
    minus(i) -= h;
    g(i) = (PredictCpa(plus.head<3>(), plus.tail<3>()).miss -
            PredictCpa(minus.head<3>(), minus.tail<3>()).miss) /
           (2.0 * h);
  }
  return g.dot(P * g);
}

}  // namespace avoidlab
