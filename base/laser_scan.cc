#include "base/laser_scan.h"

namespace legd {

std::vector<ScanPoint> ValidPoints(const LaserScan& scan) {
  std::vector<ScanPoint> points;
  points.reserve(scan.ranges_m.size());
  ForEachBeamDirection(scan, [&](size_t i, double c, double s) {
    const float r = scan.ranges_m[i];
    if (!scan.IsValidRange(r)) return;
    // Field by field: a braced temporary is built on the stack and copied
    // with overlapping loads that stall on the stores just made.
    ScanPoint& p = points.emplace_back();
    p.beam = static_cast<int>(i);
    p.range = r;
    p.x = r * c;
    p.y = r * s;
  });
  return points;
}

}  // namespace legd
