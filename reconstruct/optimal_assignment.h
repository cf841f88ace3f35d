// reconstruct/optimal_assignment.h — the minimum-cost assignment of rows to columns (the linear assignment
// problem), where a row or a column may also stay unassigned at a fixed price: what labelling needs to give
// each model marker at most one point and each point at most one marker.
//
// Minimises sum over assigned (r, c) of cost(r, c) + unassigned_cost x (rows left + columns left) / 2: a pair
// is made only when its cost is below unassigned_cost (leaving both would cost as much), and entries that are
// not finite (or at least unassigned_cost) are never paired. Solved exactly with the Hungarian method with
// potentials (H. W. Kuhn, "The Hungarian method for the assignment problem", Naval Research Logistics
// Quarterly 2, 1955; the O(n^3) form of Jonker and Volgenant's shortest augmenting paths) on the square
// problem of size rows + columns in which row r's dummy column and column c's dummy row cost unassigned_cost
// / 2 each, so that leaving a row and a column unpaired costs unassigned_cost.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace mocap {

// For each row, its column, or -1 when unassigned. unassigned_cost > 0 and finite (std::invalid_argument
// otherwise); costs may be +infinity (forbidden pairs) but not NaN (std::invalid_argument).
std::vector<int> MinimumCostAssignment(const Eigen::MatrixXd& cost, double unassigned_cost);

}  // namespace mocap
