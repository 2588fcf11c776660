#pragma once

#include <cmath>
#include <cstddef>
#include <optional>

#include "Eigen/Dense"

namespace legd::perception {

struct CircleFit {
  double radius_m = 0;
  double sum_squared_residuals_m2 = 0;  // sum of (radius - distance to the centre)^2
};

// The least-squares circle through points i = 0..n-1 given by x(i), y(i)
// (linear least squares: [-2x -2y 1] (xc, yc, c)^T = -(x^2 + y^2)), with the
// points centred on (mx, my) first, which keeps the normal equations well
// conditioned (the radius does not depend on it). Nothing for fewer than 3
// points or collinear ones. A header template so that callers with points in
// any layout accumulate in the same order and get the same bits.
template <typename X, typename Y>
std::optional<CircleFit> FitCircle(size_t n, double mx, double my, const X& x, const Y& y) {
  if (n < 3) return std::nullopt;
  // Normal equations A^T A s = A^T b, accumulated in O(n) with no allocation.
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    const double u = x(i) - mx, v = y(i) - my;
    const Eigen::Vector3d row(-2 * u, -2 * v, 1);
    AtA.noalias() += row * row.transpose();
    Atb += row * (-(u * u + v * v));
  }
  Eigen::FullPivLU<Eigen::Matrix3d> lu(AtA);
  // Collinear points make A^T A singular (relative to its scale).
  lu.setThreshold(1e-10);
  if (lu.rank() != 3) return std::nullopt;
  const Eigen::Vector3d s = lu.solve(Atb);
  const double r2 = s(0) * s(0) + s(1) * s(1) - s(2);
  CircleFit fit;
  fit.radius_m = r2 > 0 ? std::sqrt(r2) : 0.0;
  for (size_t i = 0; i < n; ++i) {
    const double du = x(i) - mx - s(0), dv = y(i) - my - s(1);
    const double d = fit.radius_m - std::sqrt(du * du + dv * dv);
    fit.sum_squared_residuals_m2 += d * d;
  }
  return fit;
}

}  // namespace legd::perception
