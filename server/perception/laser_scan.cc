#include "server/perception/laser_scan.h"

namespace legd::perception {

std::vector<ScanPoint> ValidPoints(const LaserScan& scan) {
  std::vector<ScanPoint> points;
  points.reserve(scan.ranges_m.size());
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!scan.IsValidRange(r)) continue;
    const double a = scan.BeamAngle(i);
    points.push_back({static_cast<int>(i), r, r * std::cos(a), r * std::sin(a)});
  }
  return points;
}

}  // namespace legd::perception
