#include "server/following/swept_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legd::following {
namespace {

constexpr double kStraight = 1e-4;  // below this curvature (1/m) an arc is a line
constexpr double kInf = std::numeric_limits<double>::infinity();

// Travel along a straight line (the x axis) until the circle of radius c
// around the moving centre touches (x, y).
double StraightContact(double x, double y, double c) {
  if (std::abs(y) >= c) return kInf;
  const double half_chord = std::sqrt(c * c - y * y);
  if (x - half_chord >= 0) return x - half_chord;  // ahead
  return x > 0 ? 0.0 : kInf;                       // inside: blocked only while it gets closer
}

// The same along a circle of radius R = 1/curvature around (0, R).
double ArcContact(double x, double y, double c, double curvature) {
  const double radius = 1.0 / curvature, r = std::abs(radius);
  const double dx = x, dy = y - radius;
  const double rho = std::hypot(dx, dy);  // the point's distance from the turn centre
  // Angle the centre must sweep, in the direction of travel, to line up
  // with the point: in (-π, π], negative when the point is behind.
  const double phi = curvature > 0 ? std::atan2(dx, -dy) : std::atan2(dx, dy);
  // Half the angle over which the moving centre stays within c of the point
  // (law of cosines): the centre circle and the point's clearance circle.
  if (rho < 1e-12) return r <= c ? (phi > 0 ? 0.0 : kInf) : kInf;
  const double cos_half = (r * r + rho * rho - c * c) / (2 * r * rho);
  if (cos_half >= 1) return kInf;  // the path never comes within c
  const double half = cos_half <= -1 ? M_PI : std::acos(cos_half);
  if (phi - half >= 0) return (phi - half) * r;     // ahead
  if (phi + half > 0) return phi > 0 ? 0.0 : kInf;  // inside now
  return kInf;                                      // behind
}

// How far along the unit direction (ux, uy) from (sx, sy) the ray leaves
// the circle of radius c round the base origin, plus a millimetre so the
// point lies just outside it; 0 when the ray starts outside.
double ExitDistance(double sx, double sy, double ux, double uy, double c) {
  const double b = sx * ux + sy * uy, q = sx * sx + sy * sy - c * c;
  if (q >= 0) return 0;
  return -b + std::sqrt(b * b - q) + 1e-3;
}

}  // namespace

SweptPath::SweptPath(const std::vector<MountedScan>& scans, double clearance_m, double lookahead_m,
                     std::optional<std::pair<double, double>> ignore, double ignore_radius_m)
    : clearance_m_(clearance_m) {
  for (const MountedScan& m : scans)
    AddScan(*m.scan, m.on_base, lookahead_m, ignore, ignore_radius_m);
  std::sort(points_.begin(), points_.end(),
            [](const Point& a, const Point& b) { return a.norm < b.norm; });
}

void SweptPath::AddScan(const LaserScan& scan, const Rigid2& sensor_on_base, double lookahead_m,
                        const std::optional<std::pair<double, double>>& ignore,
                        double ignore_radius_m) {
  const double clearance_m = clearance_m_;
  const double reach_m = lookahead_m + clearance_m;
  // No point beyond this range from the LiDAR comes within reach of the base.
  const double max_range_m = reach_m + std::hypot(sensor_on_base.x, sensor_on_base.y);
  // The beam's direction on the base: its direction in the scan turned by
  // the mounting yaw.
  const double cy = std::cos(sensor_on_base.yaw), sy = std::sin(sensor_on_base.yaw);
  ForEachBeamDirection(scan, [&](size_t i, double sc, double ss) {
    const double ux = cy * sc - sy * ss, uy = sy * sc + cy * ss;
    // Any beam within 30° of the base's straight back counts as seeing
    // behind, with a return or without (no return: nothing there).
    if (ux < -0.866) sees_behind_ = true;
    const float r = scan.ranges_m[i];
    // +inf: no return within range, free. NaN (a lost packet, an error
    // point) or below the minimum range (too close to tell): unknown, so
    // something may stand right at the footprint's edge along that beam.
    const bool unknown = std::isnan(r) || r < scan.range_min_m;
    if (!unknown && (!std::isfinite(r) || r > max_range_m)) return;
    const double d =
        unknown ? ExitDistance(sensor_on_base.x, sensor_on_base.y, ux, uy, clearance_m) : r;
    const double x = sensor_on_base.x + d * ux, y = sensor_on_base.y + d * uy;
    if (x * x + y * y > reach_m * reach_m) return;
    if (ignore && std::hypot(x - ignore->first, y - ignore->second) < ignore_radius_m) return;
    points_.push_back({x, y, std::sqrt(x * x + y * y)});
  });
}

double SweptPath::FreeLength(double curvature_per_m, bool forward, double heading_rad) const {
  double free = kInf;
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  for (const Point& p : points_) {
    // The centre travels at least as far as it gets from the origin, and
    // touches p only within the clearance of it: no point farther than
    // free + clearance can shorten the free length, nor can any after it
    // (nearest first). The slack (1 um) covers the rounding of the contact
    // distance, which on a nearly straight arc is ~1e-7 m.
    if (p.norm - clearance_m_ > free + 1e-6) break;
    double x = c * p.x + s * p.y, y = -s * p.x + c * p.y;
    // Driving backwards is driving forwards in the mirrored frame with the
    // same path curvature.
    if (!forward) x = -x;
    free = std::min(free, std::abs(curvature_per_m) < kStraight
                              ? StraightContact(x, y, clearance_m_)
                              : ArcContact(x, y, clearance_m_, curvature_per_m));
  }
  return free;
}

}  // namespace legd::following
