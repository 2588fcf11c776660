#include "server/perception/svdd/kernel.h"

namespace legd::perception {

Eigen::MatrixXd GramMatrix(
    KernelType type, double gamma,
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& X) {
  const int n = static_cast<int>(X.rows()), d = static_cast<int>(X.cols());
  Eigen::MatrixXd K(n, n);
  for (int i = 0; i < n; ++i) {
    K(i, i) = KernelValue(type, gamma, X.row(i).data(), X.row(i).data(), d);
    for (int j = i + 1; j < n; ++j) {
      K(i, j) = K(j, i) = KernelValue(type, gamma, X.row(i).data(), X.row(j).data(), d);
    }
  }
  return K;
}

}  // namespace legd::perception
