#include "avoidlab/tuning/pareto_front.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace avoidlab {
namespace {

// NaN counts as the worst value.
double Worst(double x) {
  return std::isnan(x) ? std::numeric_limits<double>::infinity() : x;
}

}  // namespace

bool Dominates(const std::vector<double>& p, const std::vector<double>& q) {
  if (p.size() != q.size()) {
    throw std::invalid_argument("Dominates: different numbers of criteria");
  }
  bool better_somewhere = false;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double a = Worst(p[k]);
    const double b = Worst(q[k]);
    if (a > b) return false;
    better_somewhere |= a < b;
  }
  return better_somewhere;
}

std::vector<std::size_t> NonDominated(
    const std::vector<std::vector<double>>& points) {
  std::vector<std::size_t> front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
      dominated = j != i && Dominates(points[j], points[i]);
    }
    if (!dominated) front.push_back(i);
  }
  return front;
}

}  // namespace avoidlab
