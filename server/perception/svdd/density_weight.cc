#include "server/perception/svdd/density_weight.h"

#include <algorithm>
#include <cmath>

#include "absl/strings/str_cat.h"

namespace legd::perception {
namespace {

double KthSmallest(std::vector<double>* d, int k) {
  std::nth_element(d->begin(), d->begin() + (k - 1), d->end());
  return (*d)[k - 1];
}

}  // namespace

absl::StatusOr<std::vector<double>> KthNeighbourDistances(const RowMatrix& X, int k) {
  const int n = static_cast<int>(X.rows());
  if (k <= 0) return absl::InvalidArgumentError("k-NN: k must be >= 1");
  if (n <= k) {
    return absl::InvalidArgumentError(
        absl::StrCat("k-NN: need more than k = ", k, " samples, have ", n));
  }
  std::vector<double> out(n), d(n - 1);
  for (int i = 0; i < n; ++i) {
    int m = 0;
    for (int j = 0; j < n; ++j) {
      if (j != i) d[m++] = (X.row(i) - X.row(j)).norm();
    }
    out[i] = KthSmallest(&d, k);
  }
  return out;
}

std::vector<double> DensityWeights(const std::vector<double>& knn) {
  std::vector<double> rho(knn.size(), 1.0);
  if (knn.empty()) return rho;
  const auto [lo, hi] = std::minmax_element(knn.begin(), knn.end());
  const double dmax = *hi;
  // Equal distances carry no density information; Eq. 2 would give every
  // sample rho = 0 and no feasible description, so all weigh the same.
  if (!(dmax > 0) || *hi - *lo <= 1e-12 * dmax) return rho;
  for (size_t i = 0; i < knn.size(); ++i) rho[i] = 1.0 - knn[i] / dmax;
  return rho;
}

double DensityWeightOf(const double* x, const RowMatrix& ref, int k, double d_max) {
  const int n = static_cast<int>(ref.rows());
  if (n == 0 || !(d_max > 0)) return 1.0;
  k = std::clamp(k, 1, n);
  std::vector<double> d(n);
  const int dims = static_cast<int>(ref.cols());
  for (int j = 0; j < n; ++j) {
    double s = 0;
    for (int c = 0; c < dims; ++c) {
      const double t = ref(j, c) - x[c];
      s += t * t;
    }
    d[j] = s;
  }
  const double dk = std::sqrt(KthSmallest(&d, k));
  return std::clamp(1.0 - dk / d_max, 0.0, 1.0);
}

}  // namespace legd::perception
