#include "base/laser_scan.h"

namespace legd {

std::vector<ScanPoint> ValidPoints(const LaserScan& scan) {
  std::vector<ScanPoint> points;
  points.reserve(scan.ranges_m.size());
  // The beam direction advances by a fixed rotation, so it is rotated rather
  // than recomputed: one sin/cos pair per block of beams instead of per beam.
  // Restarting from the exact angle every kBlock beams bounds the rounding
  // drift far below a micrometre at 30 m.
  constexpr size_t kBlock = 64;
  const double cd = std::cos(scan.angle_increment_rad), sd = std::sin(scan.angle_increment_rad);
  double c = 1, s = 0;
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (i % kBlock == 0) {
      const double a = scan.BeamAngle(i);
      c = std::cos(a);
      s = std::sin(a);
    } else {
      const double nc = c * cd - s * sd;
      s = s * cd + c * sd;
      c = nc;
    }
    const float r = scan.ranges_m[i];
    if (!scan.IsValidRange(r)) continue;
    points.push_back({static_cast<int>(i), r, r * c, r * s});
  }
  return points;
}

}  // namespace legd
