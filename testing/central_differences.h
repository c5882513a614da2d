// The Jacobian of a vector function by central differences, the one
// numerical-derivative check every Jacobian test uses.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <type_traits>

namespace avoidlab::testing_support {

// Column j is (f(x + h_j e_j) - f(x - h_j e_j)) / (2 h_j) with h_j =
// steps(j); `difference(a, b)` forms a - b (give one that wraps an angle
// where f crosses the +-pi cut). Truncation error is O(h^2), rounding
// O(eps |f| / h): a step near eps^(1/3) of the coordinate's scale balances
// them.
template <typename Function, typename Vector,
          typename Difference = std::minus<>>
auto CentralDifferenceJacobian(const Function& f, const Vector& x,
                               const std::type_identity_t<Vector>& steps,
                               const Difference& difference = {}) {
  using Value = typename decltype(f(x))::PlainObject;
  Eigen::Matrix<double, Value::RowsAtCompileTime, Vector::RowsAtCompileTime>
      jacobian(f(x).size(), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    Vector plus = x;
    Vector minus = x;
    plus(j) += steps(j);
    minus(j) -= steps(j);
    const Value f_plus = f(plus);
    const Value f_minus = f(minus);
    jacobian.col(j) = difference(f_plus, f_minus) / (2.0 * steps(j));
  }
  return jacobian;
}

// h_j = relative * max(floor, |x_j|): a step that follows each coordinate's
// size, with a floor for coordinates near zero.
template <typename Vector>
Vector RelativeSteps(const Vector& x, double relative, double floor) {
  Vector steps = x;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    steps(j) = relative * std::max(floor, std::abs(x(j)));
  }
  return steps;
}

}  // namespace avoidlab::testing_support
