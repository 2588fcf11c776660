#include "server/perception/scan_decimation.h"

#include <algorithm>
#include <cmath>

namespace legd::perception {

int DetectionStride(const LaserScan& scan, double target_increment_rad) {
  const double inc = std::abs(scan.angle_increment_rad);
  if (target_increment_rad <= 0 || inc <= 0) return 1;
  return std::max(1, static_cast<int>(std::lround(target_increment_rad / inc)));
}

LaserScan DecimateScan(const LaserScan& scan, int stride) {
  LaserScan out;
  out.sequence = scan.sequence;
  out.acquisition_time = scan.acquisition_time;
  out.angle_min_rad = scan.angle_min_rad;
  out.angle_increment_rad = scan.angle_increment_rad * stride;
  out.range_min_m = scan.range_min_m;
  out.range_max_m = scan.range_max_m;
  for (size_t i = 0; i < scan.ranges_m.size(); i += static_cast<size_t>(stride)) {
    out.ranges_m.push_back(scan.ranges_m[i]);
    if (i < scan.intensities.size()) out.intensities.push_back(scan.intensities[i]);
    if (i < scan.beam_time_offset_s.size())
      out.beam_time_offset_s.push_back(scan.beam_time_offset_s[i]);
  }
  return out;
}

}  // namespace legd::perception
