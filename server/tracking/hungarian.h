#pragma once

#include <utility>
#include <vector>

#include "Eigen/Core"

namespace legd::tracking {

// Minimum-cost maximum-cardinality assignment between the rows and columns
// of a rectangular cost matrix. Entries that are NaN or infinite are
// forbidden pairs. Among all matchings with the most allowed pairs, returns
// one of least total cost, as (row, column) pairs sorted by row.
//
// Forbidden entries are replaced by a cost so large that one of them costs
// more than any set of allowed ones, then the square-padded problem is solved
// exactly by the shortest-augmenting-path Hungarian method (O(n^3)); pairs
// that landed on a forbidden entry are dropped.
std::vector<std::pair<int, int>> SolveAssignment(const Eigen::MatrixXd& cost);

}  // namespace legd::tracking
