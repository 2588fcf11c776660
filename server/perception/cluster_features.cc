#include "server/perception/cluster_features.h"

#include <algorithm>
#include <cmath>

#include "absl/container/inlined_vector.h"
#include "server/perception/circle_fit.h"
#include "server/perception/shape_features.h"

namespace legd::perception {
namespace {

constexpr double kTwoPi = 6.283185307179586;

double Norm(double x, double y) { return std::sqrt(x * x + y * y); }

// Scratch for one cluster's coordinates; legs have tens of points, so the
// buffer lives on the stack and no cluster allocates.
using Scratch = absl::InlinedVector<double, 128>;

template <typename It>
double Median(It begin, It end) {
  const size_t n = static_cast<size_t>(end - begin);
  It mid = begin + n / 2;
  std::nth_element(begin, mid, end);
  if (n % 2 == 1) return *mid;
  // Even count: the mean of the two middle values; the lower one is the
  // largest element left of mid after nth_element.
  return 0.5 * (*mid + *std::max_element(begin, mid));
}

// sqrt of a quantity that is >= 0 in exact arithmetic but may round below it.
double SafeSqrt(double v) { return v > 0 ? std::sqrt(v) : 0.0; }

// Replaces a non-finite value (which only degenerate input could produce) by 0,
// so that no NaN ever leaves this file.
double Finite(double v) { return std::isfinite(v) ? v : 0.0; }

}  // namespace

ClusterFeatures ComputeOutlineFeatures(const PointCluster& c) {
  ClusterFeatures f;
  if (c.points.empty()) return f;
  const auto& p = c.points;
  const size_t n = p.size();
  f.num_points = static_cast<double>(n);
  double sum_l = 0;
  for (size_t i = 0; i + 1 < n; ++i) sum_l += Norm(p[i + 1].x - p[i].x, p[i + 1].y - p[i].y);
  f.girth_m = f.boundary_length_m = sum_l;
  f.width_m = Norm(p.back().x - p.front().x, p.back().y - p.front().y);
  return f;
}

ClusterFeatures ComputeBasicFeatures(const PointCluster& c, const LaserScan& scan) {
  ClusterFeatures f = ComputeOutlineFeatures(c);
  AddBasicFeatures(c, scan, &f);
  return f;
}

void AddBasicFeatures(const PointCluster& c, const LaserScan& scan, ClusterFeatures* out) {
  ClusterFeatures& f = *out;
  if (c.points.empty()) return;
  const auto& p = c.points;
  const size_t n = p.size();
  const double sum_l = f.girth_m;
  Scratch xy(2 * n);  // x then y
  for (size_t i = 0; i < n; ++i) {
    xy[i] = p[i].x;
    xy[n + i] = p[i].y;
  }
  f.median_x_m = Median(xy.begin(), xy.begin() + n);
  f.median_y_m = Median(xy.begin() + n, xy.end());
  f.distance_m = Norm(f.median_x_m, f.median_y_m);
  f.distance_per_point_m = f.distance_m / n;
  f.mean_spacing_m = n > 1 ? sum_l / (n - 1) : 0.0;
  const double expected = f.distance_m * std::abs(scan.angle_increment_rad);
  f.spacing_ratio = expected > 0 ? f.mean_spacing_m / expected : 0.0;
}

ClusterFeatures ComputeFeatures(const PointCluster& c, const LaserScan& scan) {
  ClusterFeatures f = ComputeBasicFeatures(c, scan);
  CompleteFeatures(c, scan, &f);
  return f;
}

void AddOcclusionFeatures(const PointCluster& c, const LaserScan& scan, ClusterFeatures* out) {
  ClusterFeatures& f = *out;
  const auto& p = c.points;
  if (p.empty()) return;
  // The neighbouring beam valid and nearer means something in front hides
  // part of the object.
  const int first = p.front().beam, last = p.back().beam;
  const int nb = static_cast<int>(scan.ranges_m.size());
  if (first > 0 && first - 1 < nb && scan.IsValidRange(scan.ranges_m[first - 1]) &&
      scan.ranges_m[first - 1] > p.front().range) {
    f.occluded_right = 0;
  }
  if (last + 1 < nb && scan.IsValidRange(scan.ranges_m[last + 1]) &&
      scan.ranges_m[last + 1] > p.back().range) {
    f.occluded_left = 0;
  }
}

void CompleteFeatures(const PointCluster& c, const LaserScan& scan, ClusterFeatures* out) {
  AddRichFeatures(c, scan, out);
  AddShapeFeatures(c, scan, out);
}

void AddRichFeatures(const PointCluster& c, const LaserScan& scan, ClusterFeatures* out) {
  AddOcclusionFeatures(c, scan, out);
  ClusterFeatures& f = *out;
  const auto& p = c.points;
  const size_t n = p.size();
  if (n == 0) return;
  const double medx = f.median_x_m, medy = f.median_y_m;

  double mx = 0, my = 0;
  for (const auto& q : p) {
    mx += q.x;
    my += q.y;
  }
  mx /= n;
  my /= n;

  double sum_sq = 0, sum_med = 0;
  for (const auto& q : p) {
    sum_sq += (q.x - mx) * (q.x - mx) + (q.y - my) * (q.y - my);
    sum_med += Norm(q.x - medx, q.y - medy);
  }
  f.std_m = n > 1 ? SafeSqrt(sum_sq / (n - 1)) : 0.0;
  f.avg_median_dev_m = sum_med / n;

  // Linearity: the smallest eigenvalue of the scatter matrix is the sum of
  // squared distances to the best-fit line through the mean.
  double sxx = 0, syy = 0, sxy = 0;
  for (const auto& q : p) {
    sxx += (q.x - mx) * (q.x - mx);
    syy += (q.y - my) * (q.y - my);
    sxy += (q.x - mx) * (q.y - my);
  }
  const double tr = sxx + syy, det = sxx * syy - sxy * sxy;
  f.linearity_m2 = std::max(0.0, 0.5 * tr - SafeSqrt(0.25 * tr * tr - det));

  // Fewer than 3 points or collinear points have no circle: radius and
  // circularity stay 0.
  if (const auto circle = FitCircle(
          n, mx, my, [&p](size_t i) { return p[i].x; }, [&p](size_t i) { return p[i].y; })) {
    f.radius_m = Finite(circle->radius_m);
    f.circularity_m2 = Finite(circle->sum_squared_residuals_m2);
  }

  // The n - 1 consecutive distances, once (the norm of a difference and of
  // its negation are the same number).
  Scratch step(n > 1 ? n - 1 : 0);
  for (size_t i = 0; i + 1 < n; ++i) step[i] = Norm(p[i + 1].x - p[i].x, p[i + 1].y - p[i].y);

  // Boundary regularity over the n - 1 segments, with leg_tracker's
  // normalisation by the number of points.
  const double sum_l = f.girth_m;
  double sum_l2 = 0;
  for (size_t i = 0; i + 1 < n; ++i) sum_l2 += step[i] * step[i];
  f.boundary_regularity_m = n > 1 ? SafeSqrt((sum_l2 - sum_l * sum_l / n) / (n - 1)) : 0.0;

  // Curvature and angular difference over consecutive triples.
  double curv = 0, ang = 0;
  for (size_t i = 1; i + 1 < n; ++i) {
    const double ax = p[i - 1].x - p[i].x, ay = p[i - 1].y - p[i].y;
    const double bx = p[i + 1].x - p[i].x, by = p[i + 1].y - p[i].y;
    const double l1 = step[i - 1], l2 = step[i];
    const double l3 = Norm(p[i + 1].x - p[i - 1].x, p[i + 1].y - p[i - 1].y);
    const double area = 0.5 * std::abs(ax * by - ay * bx);
    if (l1 > 0 && l2 > 0 && l3 > 0) curv += 4 * area / (l1 * l2 * l3);
    double theta = std::atan2(bx * ay - by * ax, bx * ax + by * ay);
    if (theta < 0) theta += kTwoPi;
    ang += theta;
  }
  f.mean_curvature = Finite(curv / n);
  f.mean_angular_difference_rad = Finite(ang / n);

  // Inscribed angle at each inner point between the first and the last point.
  double s_iav = 0, s_iav2 = 0;
  for (size_t i = 1; i + 1 < n; ++i) {
    const double ax = p.front().x - p[i].x, ay = p.front().y - p[i].y;
    const double bx = p.back().x - p[i].x, by = p.back().y - p[i].y;
    const double na = Norm(ax, ay), nbn = Norm(bx, by);
    double theta = 0;
    if (na > 0 && nbn > 0) {
      theta = std::acos(std::clamp((ax * bx + ay * by) / (na * nbn), -1.0, 1.0));
    }
    s_iav += theta;
    s_iav2 += theta * theta;
  }
  f.iav_rad = s_iav / n;
  f.iav_std_rad = n > 1 ? SafeSqrt((s_iav2 - s_iav * s_iav / n) / (n - 1)) : 0.0;
}

std::vector<double> FeatureVector(const ClusterFeatures& f, FeatureSet set) {
  if (set == FeatureSet::kPaper) return {f.girth_m, f.width_m};
  if (set == FeatureSet::kShape) {
    return {f.width_m,
            f.occluded_right,
            f.occluded_left,
            f.shape_points,
            f.shape_girth_m,
            f.shape_std_m,
            f.shape_linearity_m,
            f.shape_circularity_m,
            f.shape_radius_m,
            f.shape_iav_rad,
            f.shape_iav_std_rad,
            f.shape_bulge,
            f.shape_spacing_ratio};
  }
  return {f.num_points,
          f.std_m,
          f.avg_median_dev_m,
          f.occluded_right,
          f.occluded_left,
          f.width_m,
          f.linearity_m2,
          f.circularity_m2,
          f.radius_m,
          f.boundary_length_m,
          f.boundary_regularity_m,
          f.mean_curvature,
          f.mean_angular_difference_rad,
          f.iav_rad,
          f.iav_std_rad,
          f.mean_spacing_m,
          f.spacing_ratio};
}

std::vector<std::string> FeatureNames(FeatureSet set) {
  if (set == FeatureSet::kPaper) return {"girth_m", "width_m"};
  if (set == FeatureSet::kShape) {
    return {"width_m",
            "occluded_right",
            "occluded_left",
            "shape_points",
            "shape_girth_m",
            "shape_std_m",
            "shape_linearity_m",
            "shape_circularity_m",
            "shape_radius_m",
            "shape_iav_rad",
            "shape_iav_std_rad",
            "shape_bulge",
            "shape_spacing_ratio"};
  }
  return {"num_points",
          "std_m",
          "avg_median_dev_m",
          "occluded_right",
          "occluded_left",
          "width_m",
          "linearity_m2",
          "circularity_m2",
          "radius_m",
          "boundary_length_m",
          "boundary_regularity_m",
          "mean_curvature",
          "mean_angular_difference_rad",
          "iav_rad",
          "iav_std_rad",
          "mean_spacing_m",
          "spacing_ratio"};
}

}  // namespace legd::perception
