#include "server/tracking/hungarian.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legd::tracking {
namespace {

// Hungarian method with potentials for an n x m matrix, n <= m. Returns the
// column assigned to each row.
std::vector<int> SolveRowsLeqCols(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows()), m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  // 1-based with a virtual column 0, the textbook formulation.
  std::vector<double> u(n + 1, 0), v(m + 1, 0);
  std::vector<int> p(m + 1, 0), way(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p[0] = i;
    int j0 = 0;
    std::vector<double> minv(m + 1, inf);
    std::vector<bool> used(m + 1, false);
    do {
      used[j0] = true;
      const int i0 = p[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = a(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
    } while (p[j0] != 0);
    do {
      const int j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (p[j] != 0) row_to_col[p[j] - 1] = j - 1;
  }
  return row_to_col;
}

}  // namespace

std::vector<std::pair<int, int>> SolveAssignment(const Eigen::MatrixXd& cost) {
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  std::vector<std::pair<int, int>> out;
  if (rows == 0 || cols == 0) return out;
  double c = 0;
  bool any = false;
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      if (std::isfinite(cost(i, j))) {
        c = std::max(c, std::abs(cost(i, j)));
        any = true;
      }
    }
  }
  if (!any) return out;
  // With all allowed costs in [-c', c'] (c' = c + 1) and r = min(rows, cols)
  // pairs, one forbidden edge (l) plus r - 1 best ones costs more than r
  // worst allowed ones when l > (2r - 1) c'.
  const int r = std::min(rows, cols);
  const double big = 2.0 * r * (c + 1.0) + 1.0;
  const bool transpose = rows > cols;
  Eigen::MatrixXd a = transpose ? Eigen::MatrixXd(cost.transpose()) : cost;
  a = a.unaryExpr([big](double x) { return std::isfinite(x) ? x : big; });
  const std::vector<int> assign = SolveRowsLeqCols(a);
  for (int i = 0; i < static_cast<int>(assign.size()); ++i) {
    const int j = assign[i];
    if (j < 0) continue;
    const int row = transpose ? j : i, col = transpose ? i : j;
    if (std::isfinite(cost(row, col))) out.emplace_back(row, col);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace legd::tracking
