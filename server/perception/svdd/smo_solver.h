#pragma once

#include <vector>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace legd::perception {

// Solves the SVDD dual (with or without negative examples), written as
//   min_a  1/2 a^T Q a + p^T a   s.t.  y^T a = 1,  0 <= a_i <= C_i,
// with y_i = +1 for targets and -1 for outliers, Q_ij = 2 y_i y_j K_ij and
// p_i = -y_i K_ii (Tax & Duin 2004; the density-weighted bounds C_i = C rho_i
// of Cha et al. 2014 enter through `upper`).
//
// Sequential minimal optimisation: each step moves the pair (i, j) chosen by
// the maximal-violating-pair rule with second-order selection of j (Fan, Chen
// & Lin 2005) along the one direction that keeps y^T a fixed, clipped to the
// box. Stops when the KKT violation m(a) - M(a) <= tolerance or after
// max_iterations.
struct SmoProblem {
  Eigen::MatrixXd kernel;     // K, n x n, symmetric
  std::vector<int> label;     // +1 target, -1 outlier
  std::vector<double> upper;  // C_i >= 0 (0 pins a_i to 0)
};

struct SmoOptions {
  double tolerance = 1e-6;
  int max_iterations = 100000;
};

struct SmoResult {
  std::vector<double> alpha;  // a_i in [0, C_i]
  double r_squared = 0;       // squared radius in feature space
  double self_term = 0;       // sum_ij y_i a_i y_j a_j K_ij
  int iterations = 0;
  bool converged = false;
  double kkt_violation = 0;  // m(a) - M(a) at exit
};

// Fails with INVALID_ARGUMENT on inconsistent sizes, a negative bound, no
// target, or bounds that make y^T a = 1 infeasible (sum of target C_i < 1,
// e.g. C too small for the number of samples).
absl::StatusOr<SmoResult> SolveSvddDual(const SmoProblem& problem, const SmoOptions& options);

}  // namespace legd::perception
