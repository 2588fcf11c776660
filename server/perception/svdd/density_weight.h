#pragma once

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace legd::perception {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Distance from each row of X to its k-th nearest other row (Euclidean), by
// brute force. Fails when X has k or fewer rows or k is 0.
absl::StatusOr<std::vector<double>> KthNeighbourDistances(const RowMatrix& X, int k);

// The paper's density weight (Eq. 2): rho_i = 1 - d_k(x_i) / max_j d_k(x_j),
// in [0, 1]: near 1 in the densest place, 0 for the sparsest sample (whose
// bound C rho is then 0: it may lie outside at no cost). When all k-NN
// distances are equal (including all 0) every rho is 1.
std::vector<double> DensityWeights(const std::vector<double>& knn_distances);

// rho for a new point against a reference set: 1 - d_k(x, ref) / d_max, clamped
// to [0, 1]; k is capped at the reference size.
double DensityWeightOf(const double* x, const RowMatrix& reference, int k, double d_max);

}  // namespace legd::perception
