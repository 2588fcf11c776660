#include "base/laser_scan.h"

#include <algorithm>

namespace legd {

std::vector<ScanPoint> ValidPoints(const LaserScan& scan) {
  // Each block of kBlock beams starts from its exact angle and turns by the
  // increment beam after beam, which bounds the rounding drift far below a
  // micrometre at 30 m. The turning is a chain of dependent multiplications,
  // so kLanes blocks turn side by side into a small buffer (the same
  // arithmetic in the same order for every beam, so the same values as one
  // block after another, in a fraction of the time).
  constexpr size_t kBlock = 64, kLanes = 4, kGroup = kBlock * kLanes;
  const size_t n = scan.ranges_m.size();
  const double cd = std::cos(scan.angle_increment_rad), sd = std::sin(scan.angle_increment_rad);
  std::vector<ScanPoint> points;
  points.reserve(n);
  double dc[kGroup], ds[kGroup];
  for (size_t group = 0; group < n; group += kGroup) {
    const size_t lanes = std::min(kLanes, (n - group + kBlock - 1) / kBlock);
    double c[kLanes] = {}, s[kLanes] = {};
    for (size_t l = 0; l < lanes; ++l) {
      const double a = scan.BeamAngle(group + l * kBlock);
      c[l] = std::cos(a);
      s[l] = std::sin(a);
    }
    // Unused lanes turn zeros, harmlessly.
    for (size_t j = 0; j < kBlock; ++j) {
      for (size_t l = 0; l < kLanes; ++l) {
        dc[l * kBlock + j] = c[l];
        ds[l * kBlock + j] = s[l];
        const double nc = c[l] * cd - s[l] * sd;
        s[l] = s[l] * cd + c[l] * sd;
        c[l] = nc;
      }
    }
    const size_t end = std::min(n, group + kGroup);
    for (size_t i = group; i < end; ++i) {
      const float r = scan.ranges_m[i];
      if (!scan.IsValidRange(r)) continue;
      // Field by field: a braced temporary is built on the stack and copied
      // with overlapping loads that stall on the stores just made.
      ScanPoint& p = points.emplace_back();
      p.beam = static_cast<int>(i);
      p.range = r;
      p.x = r * dc[i - group];
      p.y = r * ds[i - group];
    }
  }
  return points;
}

}  // namespace legd
