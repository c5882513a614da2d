#pragma once

// Optimal track-to-detection assignment (the global nearest neighbour
// association of Blackman's "Multiple-Target Tracking"): rows are tracks,
// columns detections, cost(i, j) the cost of giving detection j to track i
// (e.g. a normalised innovation squared, or its negative log-likelihood).
// An assignment a gives each row a distinct column or none (-1), and costs
//   J(a) = sum over assigned rows of cost(i, a_i)
//          + unassigned_cost * (number of unassigned rows);
// an entry that is not finite or is >= unassigned_cost is a pair gated out,
// never assigned. The minimiser of J is found exactly by the Hungarian
// (Kuhn-Munkres) algorithm with row and column potentials on the rows x
// (columns + rows) matrix that gives every row a dummy column costing
// unassigned_cost: taking a dummy column is leaving the row unassigned.

#include <Eigen/Core>
#include <vector>

namespace avoidlab {

// Returns, for each row of `cost` (any size, 0 rows or 0 columns
// included), the column assigned to it or -1, minimising J above. Each
// column is used at most once; a gated-out entry is never assigned, a row
// whose every entry is gated out is -1. Among equal-cost optima the result
// is deterministic: each search step takes the lowest-indexed column of
// least reduced cost, and an entry costing exactly unassigned_cost (gated)
// loses to leaving the row unassigned.
//
// unassigned_cost = +infinity gates nothing finite out and makes J
// lexicographic: as many rows as possible are assigned, and among those
// assignments the sum of costs is least. -infinity gates everything out.
// Throws std::invalid_argument when unassigned_cost is NaN.
//
// Time O(R^2 (R + C)) for R rows and C columns (O(n^3) for n x n), memory
// O(R + C) besides the result. Costs enter as differences of potentials, so
// magnitudes near the largest double overflow.
std::vector<int> OptimalAssignment(const Eigen::MatrixXd& cost,
                                   double unassigned_cost);

}  // namespace avoidlab
