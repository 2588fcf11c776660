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

// Minimum-cost assignment in which leaving a row unassigned costs
// `row_miss` and a column `col_miss`: a pair is made only where it is
// cheaper than leaving both alone, and a row never takes a poor column just
// to raise the number of pairs (global nearest neighbour with a
// non-assignment cost). NaN or infinite entries are forbidden.
std::vector<std::pair<int, int>> SolveAssignmentWithMisses(const Eigen::MatrixXd& cost,
                                                           double row_miss, double col_miss);

}  // namespace legd::tracking
