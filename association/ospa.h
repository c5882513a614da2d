#pragma once

// The optimal sub-pattern assignment (OSPA) distance of Schuhmacher, Vo &
// Vo 2008 ("A consistent metric for performance evaluation of multi-object
// filters"): a metric between finite sets of points that charges both
// where the points are and how many there are. For X = {x_1..x_m} and
// Y = {y_1..y_n} with m <= n (else swap), cutoff c > 0 and order p >= 1,
//   d_p^c(X, Y) = ( (1/n) ( min over injections pi of
//                   sum_i min(|x_i - y_pi(i)|, c)^p + c^p (n - m) ) )^(1/p),
// 0 when both sets are empty and c when exactly one is. A pair farther
// apart than c, and each point without a partner, costs c. The distance
// splits into a localisation and a cardinality part,
//   d^p = localisation^p + cardinality^p,
//   localisation = ( (1/n) sum_i min(|x_i - y_pi(i)|, c)^p )^(1/p),
//   cardinality  = ( (1/n) c^p (n - m) )^(1/p).
// The minimising injection is found exactly (OptimalAssignment).

#include <Eigen/Core>
#include <span>

namespace avoidlab {

struct OspaParts {
  double distance = 0.0;      // d_p^c above [units of the points]
  double localisation = 0.0;  // from the paired points
  double cardinality = 0.0;   // from the unpaired points
};

// OSPA of the point sets `x` and `y` (symmetric in them up to rounding), with
// cutoff `cutoff_c` > 0 (+infinity allowed) and order `order_p` >= 1. A
// distance that is NaN counts as the cutoff. Time O(m^2 n) for m <= n points.
// Throws std::invalid_argument when c or p is out of range.
OspaParts Ospa(std::span<const Eigen::Vector3d> x,
               std::span<const Eigen::Vector3d> y, double cutoff_c,
               double order_p);

// Ospa(x, y, cutoff_c, order_p).distance.
double OspaDistance(std::span<const Eigen::Vector3d> x,
                    std::span<const Eigen::Vector3d> y, double cutoff_c,
                    double order_p);

}  // namespace avoidlab
