#include "avoidlab/association/optimal_assignment.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace avoidlab {
namespace {

// Whether the pair of a cost entry may be assigned at all.
bool IsAdmissible(double entry, double unassigned_cost) {
  return std::isfinite(entry) && entry < unassigned_cost;
}

// The finite unassigned cost the algorithm runs with when the caller's is
// +infinity. With the admissible entries in [lo, hi], an assignment of k
// rows costs at least k lo and one of k' > k rows at most k' hi, so a cost
// u > hi + R (hi - lo) per unassigned row makes every one of k' rows
// cheaper than every one of k (k <= R): the cardinality is maximised first.
// The margin |hi| + (hi - lo) + 1 covers the rounding of the sum.
double CardinalityFirstCost(const Eigen::MatrixXd& cost) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (Eigen::Index j = 0; j < cost.cols(); ++j) {
    for (Eigen::Index i = 0; i < cost.rows(); ++i) {
      if (!std::isfinite(cost(i, j))) continue;
      lo = std::min(lo, cost(i, j));
      hi = std::max(hi, cost(i, j));
    }
  }
  const double rows = static_cast<double>(cost.rows());
  return hi + (rows + 1.0) * (hi - lo) + std::abs(hi) + 1.0;
}

}  // namespace

std::vector<int> OptimalAssignment(const Eigen::MatrixXd& cost,
                                   double unassigned_cost) {
  if (std::isnan(unassigned_cost)) {
    throw std::invalid_argument("OptimalAssignment: unassigned_cost is NaN");
  }
  const int rows = static_cast<int>(cost.rows());
  const int detections = static_cast<int>(cost.cols());
  std::vector<int> assignment(rows, -1);

  bool any_admissible = false;
  for (int j = 0; j < detections && !any_admissible; ++j) {
    for (int i = 0; i < rows && !any_admissible; ++i) {
      any_admissible = IsAdmissible(cost(i, j), unassigned_cost);
    }
  }
  if (!any_admissible) return assignment;  // also 0 rows or 0 columns

  // Every entry of the padded matrix is finite: a gated-out pair costs the
  // same as a dummy column, and is read back as unassigned below (an
  // optimum using it is as cheap as one leaving the row unassigned).
  const double miss = std::isfinite(unassigned_cost)
                          ? unassigned_cost
                          : CardinalityFirstCost(cost);
  const int columns = detections + rows;  // detections, then dummies
  // Indices below are 1-based; row 0 and column 0 are a virtual pair the
  // row being inserted hangs from.
  auto padded = [&](int i, int k) {
    if (k > detections) return miss;
    const double entry = cost(i - 1, k - 1);
    return IsAdmissible(entry, unassigned_cost) ? entry : miss;
  };

  // Dual potentials u (rows) and v (columns) keep every reduced cost
  // padded(i, k) - u_i - v_k >= 0, with equality on matched pairs: the
  // matching is then optimal (complementary slackness). Rows are inserted
  // one at a time, each along a shortest augmenting path of reduced costs
  // (Dijkstra-like growth of an alternating tree from the new row).
  std::vector<double> u(rows + 1, 0.0);
  std::vector<double> v(columns + 1, 0.0);
  std::vector<int> row_of_column(columns + 1, 0);  // 0: column free
  std::vector<int> previous_column(columns + 1, 0);
  std::vector<double> slack(columns + 1);
  std::vector<char> in_tree(columns + 1);
  const double infinity = std::numeric_limits<double>::infinity();

  for (int new_row = 1; new_row <= rows; ++new_row) {
    row_of_column[0] = new_row;
    int column = 0;
    std::fill(slack.begin(), slack.end(), infinity);
    std::fill(in_tree.begin(), in_tree.end(), 0);
    do {
      // Grow the tree by the column of least slack (lowest index on ties).
      in_tree[column] = 1;
      const int row = row_of_column[column];
      double delta = infinity;
      int next_column = 0;
      for (int k = 1; k <= columns; ++k) {
        if (in_tree[k]) continue;
        const double reduced = padded(row, k) - u[row] - v[k];
        if (reduced < slack[k]) {
          slack[k] = reduced;
          previous_column[k] = column;
        }
        if (slack[k] < delta) {
          delta = slack[k];
          next_column = k;
        }
      }
      // Shift the potentials so that the new column's edge is tight and the
      // tree's edges stay tight.
      for (int k = 0; k <= columns; ++k) {
        if (in_tree[k]) {
          u[row_of_column[k]] += delta;
          v[k] -= delta;
        } else {
          slack[k] -= delta;
        }
      }
      column = next_column;
    } while (row_of_column[column] != 0);
    // Augment: flip the matching along the path back to the virtual column.
    do {
      const int from = previous_column[column];
      row_of_column[column] = row_of_column[from];
      column = from;
    } while (column != 0);
  }

  for (int k = 1; k <= detections; ++k) {
    const int row = row_of_column[k];
    if (row != 0 && IsAdmissible(cost(row - 1, k - 1), unassigned_cost)) {
      assignment[row - 1] = k - 1;
    }
  }
  return assignment;
}

}  // namespace avoidlab
