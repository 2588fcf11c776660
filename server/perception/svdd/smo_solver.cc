#include "server/perception/svdd/smo_solver.h"

#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"

namespace legd::perception {
namespace {

constexpr double kTau = 1e-12;

}  // namespace

absl::StatusOr<SmoResult> SolveSvddDual(const SmoProblem& pr, const SmoOptions& opt) {
  const int n = static_cast<int>(pr.label.size());
  if (n == 0) return absl::InvalidArgumentError("SVDD: no training samples");
  if (pr.kernel.rows() != n || pr.kernel.cols() != n || static_cast<int>(pr.upper.size()) != n) {
    return absl::InvalidArgumentError("SVDD: kernel, labels and bounds differ in size");
  }
  double target_capacity = 0;
  for (int i = 0; i < n; ++i) {
    if (pr.label[i] != 1 && pr.label[i] != -1) {
      return absl::InvalidArgumentError("SVDD: labels must be +1 or -1");
    }
    if (!(pr.upper[i] >= 0) || !std::isfinite(pr.upper[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat("SVDD: bound C_", i, " = ", pr.upper[i], " must be >= 0 and finite"));
    }
    if (pr.label[i] == 1) target_capacity += pr.upper[i];
  }
  if (target_capacity < 1.0 - 1e-12) {
    return absl::InvalidArgumentError(
        absl::StrCat("SVDD: infeasible: the target bounds sum to ", target_capacity,
                     " < 1, so sum(alpha) = 1 cannot hold; raise C (C >= 1/n for n targets)"));
  }
  if (!pr.kernel.allFinite()) return absl::InvalidArgumentError("SVDD: kernel has NaN or inf");

  const auto& K = pr.kernel;
  const auto& y = pr.label;
  const auto& C = pr.upper;
  SmoResult res;
  std::vector<double>& a = res.alpha;
  a.assign(n, 0.0);
  // Feasible interior start: targets share the unit mass in proportion to
  // their bounds (each stays <= C_i because the bounds sum to >= 1).
  for (int i = 0; i < n; ++i) {
    if (y[i] == 1) a[i] = C[i] / target_capacity;
  }
  // Gradient G = Q a + p, with Q_ij = 2 y_i y_j K_ij, p_i = -y_i K_ii.
  std::vector<double> G(n);
  {
    Eigen::VectorXd ya(n);
    for (int i = 0; i < n; ++i) ya(i) = y[i] * a[i];
    const Eigen::VectorXd Kya = K * ya;
    for (int i = 0; i < n; ++i) G[i] = 2.0 * y[i] * Kya(i) - y[i] * K(i, i);
  }
  const auto in_up = [&](int t) { return (y[t] == 1 && a[t] < C[t]) || (y[t] == -1 && a[t] > 0); };
  const auto in_low = [&](int t) { return (y[t] == 1 && a[t] > 0) || (y[t] == -1 && a[t] < C[t]); };

  int it = 0;
  double gap = std::numeric_limits<double>::infinity();
  for (; it < opt.max_iterations; ++it) {
    // i: maximal -y G over I_up.
    int i = -1;
    double gmax = -std::numeric_limits<double>::infinity();
    for (int t = 0; t < n; ++t) {
      if (in_up(t) && -y[t] * G[t] > gmax) {
        gmax = -y[t] * G[t];
        i = t;
      }
    }
    // j: over I_low with -y G < gmax, the largest second-order decrease.
    int j = -1;
    double gmin = std::numeric_limits<double>::infinity();
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < n; ++t) {
      if (!in_low(t)) continue;
      const double v = -y[t] * G[t];
      gmin = std::min(gmin, v);
      if (i < 0 || v >= gmax) continue;
      const double b = gmax - v;
      double quad = 2.0 * (K(i, i) + K(t, t) - 2.0 * K(i, t));
      if (quad <= 0) quad = kTau;
      const double decrease = -(b * b) / quad;
      if (decrease < best) {
        best = decrease;
        j = t;
      }
    }
    gap = gmax - gmin;
    if (i < 0 || j < 0 || gap <= opt.tolerance) break;

    // Move along d (d_i = y_i, d_j = -y_j), which keeps y^T a constant.
    double quad = 2.0 * (K(i, i) + K(j, j) - 2.0 * K(i, j));
    if (quad <= 0) quad = kTau;
    double delta = (-y[i] * G[i] + y[j] * G[j]) / quad;
    delta = std::min(delta, y[i] == 1 ? C[i] - a[i] : a[i]);
    delta = std::min(delta, y[j] == 1 ? a[j] : C[j] - a[j]);
    if (delta <= 0) break;  // cannot happen for a violating pair; guards rounding
    a[i] += y[i] * delta;
    a[j] -= y[j] * delta;
    // Snap to the bounds to keep the active sets exact.
    for (int t : {i, j}) {
      if (a[t] < 1e-15) a[t] = 0;
      if (a[t] > C[t] - 1e-15) a[t] = C[t];
    }
    // G += delta * (y_i Q_:i - y_j Q_:j) = 2 delta y_t (K_ti - K_tj).
    for (int t = 0; t < n; ++t) G[t] += 2.0 * delta * y[t] * (K(t, i) - K(t, j));
  }
  res.iterations = it;
  res.kkt_violation = gap;
  res.converged = gap <= opt.tolerance;

  Eigen::VectorXd ya(n);
  for (int i = 0; i < n; ++i) ya(i) = y[i] * a[i];
  res.self_term = ya.dot(K * ya);
  // D(x_i) = W - y_i G_i; on a free support vector D = R^2. Average those;
  // with none free, take the middle of the feasible interval, as libsvm does.
  double sum_free = 0;
  int n_free = 0;
  double lo = -std::numeric_limits<double>::infinity(),
         hi = std::numeric_limits<double>::infinity();
  for (int t = 0; t < n; ++t) {
    const double v = -y[t] * G[t];
    if (a[t] > 0 && a[t] < C[t]) {
      sum_free += v;
      ++n_free;
    } else if (in_up(t)) {
      lo = std::max(lo, v);
    } else if (in_low(t)) {
      hi = std::min(hi, v);
    }
  }
  double b;
  if (n_free > 0) {
    b = sum_free / n_free;
  } else if (std::isfinite(lo) && std::isfinite(hi)) {
    b = 0.5 * (lo + hi);
  } else {
    b = std::isfinite(lo) ? lo : (std::isfinite(hi) ? hi : 0.0);
  }
  res.r_squared = res.self_term + b;
  return res;
}

}  // namespace legd::perception
