#pragma once

// The evaluated points that no other point beats on every criterion at
// once (lower is better on each): the Pareto front a user chooses from
// when S-1, the failure rate, consistency and cost all matter.

#include <cstddef>
#include <vector>

namespace avoidlab {

// p dominates q when p <= q on every criterion and p < q on at least one
// (a NaN counts as the worst value). Throws std::invalid_argument when the
// sizes differ.
bool Dominates(const std::vector<double>& p, const std::vector<double>& q);

// Indices (ascending) of the points no other point dominates; equal points
// are all kept.
std::vector<std::size_t> NonDominated(
    const std::vector<std::vector<double>>& points);

}  // namespace avoidlab
