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

std::vector<std::pair<int, int>> SolveAssignmentWithMisses(const Eigen::MatrixXd& cost,
                                                           double row_miss, double col_miss) {
  const int n = static_cast<int>(cost.rows()), m = static_cast<int>(cost.cols());
  // Rows and columns joined by allowed pairs form independent problems
  // (gating leaves a scan's tracks and clusters in small groups); solving
  // each apart keeps the cubic method cheap in a cluttered room.
  std::vector<int> parent(n + m);
  for (int k = 0; k < n + m; ++k) parent[k] = k;
  const auto find = [&](int k) {
    while (parent[k] != k) k = parent[k] = parent[parent[k]];
    return k;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      if (std::isfinite(cost(i, j))) parent[find(i)] = find(n + j);
    }
  }
  std::vector<std::vector<int>> rows_of(n + m), cols_of(n + m);
  for (int i = 0; i < n; ++i) rows_of[find(i)].push_back(i);
  for (int j = 0; j < m; ++j) cols_of[find(n + j)].push_back(j);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<int, int>> out;
  for (int root = 0; root < n + m; ++root) {
    const std::vector<int>& rs = rows_of[root];
    const std::vector<int>& cs = cols_of[root];
    if (rs.empty() || cs.empty()) continue;
    const int a = static_cast<int>(rs.size()), b = static_cast<int>(cs.size());
    // Square of side a + b: each row's own "miss" column on the right, each
    // column's own "miss" row below, and the dummies pair up freely at no
    // cost, so every perfect matching is an assignment plus its misses.
    Eigen::MatrixXd sq = Eigen::MatrixXd::Constant(a + b, a + b, nan);
    for (int r = 0; r < a; ++r) {
      for (int s = 0; s < b; ++s) sq(r, s) = cost(rs[r], cs[s]);
      sq(r, b + r) = row_miss;
    }
    for (int s = 0; s < b; ++s) sq(a + s, s) = col_miss;
    sq.bottomRightCorner(b, a).setZero();
    for (const auto& [r, s] : SolveAssignment(sq)) {
      if (r < a && s < b) out.emplace_back(rs[r], cs[s]);
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace legd::tracking
