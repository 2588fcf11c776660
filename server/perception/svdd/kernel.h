#pragma once

#include <cmath>

#include "Eigen/Core"

namespace legd::perception {

enum class KernelType { kRbf, kLinear };

// K(a, b) for the kernels the SVDD models use.
inline double KernelValue(KernelType type, double gamma, const double* a, const double* b,
                          int dims) {
  double acc = 0;
  if (type == KernelType::kLinear) {
    for (int d = 0; d < dims; ++d) acc += a[d] * b[d];
    return acc;
  }
  for (int d = 0; d < dims; ++d) {
    const double t = a[d] - b[d];
    acc += t * t;
  }
  return std::exp(-gamma * acc);
}

// Gram matrix of the rows of X (n x d, row-major samples).
Eigen::MatrixXd GramMatrix(
    KernelType type, double gamma,
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& X);

}  // namespace legd::perception
