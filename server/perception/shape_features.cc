#include "server/perception/shape_features.h"

#include <algorithm>
#include <cmath>

#include "absl/container/inlined_vector.h"
#include "server/perception/circle_fit.h"

namespace legd::perception {
namespace {

constexpr double kPi = 3.141592653589793;
constexpr double kMaxRadiusM = 1.0;

double Finite(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

// Not std::hypot: its care for overflow costs several times a square root,
// and nothing here is near overflow.
double Norm(double x, double y) { return std::sqrt(x * x + y * y); }

// The averaged points, x then y; a leg is a handful, a wall up to the
// candidate gate's width over 2 cm.
struct Averaged {
  absl::InlinedVector<double, 64> x, y;
  size_t size() const { return x.size(); }
};

// Splits the n points into g = round(n / k) runs as even as integer
// division makes them and keeps each run's mean.
Averaged Average(const PointCluster& c, size_t k) {
  const size_t n = c.points.size();
  const size_t g = std::max<size_t>(1, (n + k / 2) / k);
  Averaged a;
  a.x.reserve(g);
  a.y.reserve(g);
  for (size_t j = 0; j < g; ++j) {
    const size_t from = j * n / g, to = (j + 1) * n / g;
    double sx = 0, sy = 0;
    for (size_t i = from; i < to; ++i) {
      sx += c.points[i].x;
      sy += c.points[i].y;
    }
    a.x.push_back(sx / static_cast<double>(to - from));
    a.y.push_back(sy / static_cast<double>(to - from));
  }
  return a;
}

}  // namespace

void AddShapeFeatures(const PointCluster& c, const LaserScan& scan, ClusterFeatures* out) {
  AddOcclusionFeatures(c, scan, out);
  ClusterFeatures& f = *out;
  const size_t n = c.points.size();
  if (n == 0) return;
  const double native = f.distance_m * std::abs(scan.angle_increment_rad);
  const double ratio = native > 0 ? kShapeSpacingM / native : 1.0;
  const size_t k = ratio > 1.5 ? static_cast<size_t>(std::lround(std::min(ratio, 1e6))) : 1;
  const Averaged a = Average(c, k);
  const size_t m = a.size();
  f.shape_points = static_cast<double>(m);

  double mx = 0, my = 0;
  for (size_t i = 0; i < m; ++i) {
    mx += a.x[i];
    my += a.y[i];
  }
  mx /= m;
  my /= m;
  double girth = 0, sxx = 0, syy = 0, sxy = 0;
  for (size_t i = 0; i < m; ++i) {
    if (i + 1 < m) girth += Norm(a.x[i + 1] - a.x[i], a.y[i + 1] - a.y[i]);
    const double u = a.x[i] - mx, v = a.y[i] - my;
    sxx += u * u;
    syy += v * v;
    sxy += u * v;
  }
  f.shape_girth_m = girth;
  f.shape_std_m = std::sqrt((sxx + syy) / m);
  // The scatter matrix's smaller eigenvalue: squared distances to the best line.
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  const double disc = 0.25 * tr * tr - det;
  f.shape_linearity_m = std::sqrt(std::max(0.0, 0.5 * tr - std::sqrt(std::max(0.0, disc))) / m);
  if (m >= 2) {
    // What the laser gives between two averaged points at this range on a
    // surface facing it is k beams' spacing; a surface seen obliquely
    // spreads its points wider.
    const double expected = native * static_cast<double>(n) / static_cast<double>(m);
    f.shape_spacing_ratio = expected > 0 ? Finite(girth / (m - 1) / expected, 0) : 0;
  }

  if (const auto circle = FitCircle(
          m, mx, my, [&a](size_t i) { return a.x[i]; }, [&a](size_t i) { return a.y[i]; })) {
    f.shape_radius_m = std::min(Finite(circle->radius_m, kMaxRadiusM), kMaxRadiusM);
    f.shape_circularity_m = Finite(std::sqrt(circle->sum_squared_residuals_m2 / m), 0);
  }

  // The inscribed angle at each inner point between the ends, and how far
  // the points bow out of the chord between the ends.
  if (m >= 3) {
    const double cx = a.x[m - 1] - a.x[0], cy = a.y[m - 1] - a.y[0];
    const double chord = Norm(cx, cy);
    double s = 0, s2 = 0, bulge = 0;
    for (size_t i = 1; i + 1 < m; ++i) {
      const double ux = a.x[0] - a.x[i], uy = a.y[0] - a.y[i];
      const double vx = a.x[m - 1] - a.x[i], vy = a.y[m - 1] - a.y[i];
      const double nu = Norm(ux, uy), nv = Norm(vx, vy);
      const double theta = nu > 0 && nv > 0
                               ? std::acos(std::clamp((ux * vx + uy * vy) / (nu * nv), -1.0, 1.0))
                               : kPi;
      s += theta;
      s2 += theta * theta;
      if (chord > 0) bulge = std::max(bulge, std::abs(cx * uy - cy * ux) / chord);
    }
    const double inner = static_cast<double>(m - 2);
    f.shape_iav_rad = s / inner;
    f.shape_iav_std_rad = std::sqrt(std::max(0.0, s2 / inner - f.shape_iav_rad * f.shape_iav_rad));
    f.shape_bulge = chord > 0 ? std::min(bulge / chord, 10.0) : 0.0;
  }
}

}  // namespace legd::perception
