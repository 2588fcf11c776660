#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "absl/time/time.h"

namespace legd {

// One 2D LiDAR revolution (or field of view) in the sensor frame: beam i
// points at angle_min_rad + i * angle_increment_rad (counter-clockwise from
// the x axis), x forward, y left.
//
// Invalid returns: NaN, ±inf, r <= range_min_m, r >= range_max_m, and
// IsValidRange is the one rule for perception. For motion they differ
// (REP 117): drivers map a device's "no echo" (nothing within range) to
// +inf, which is free space, and a missing point (a lost packet) or an
// error point to NaN, which is unknown and never free (SweptPath).
struct LaserScan {
  uint64_t sequence = 0;
  absl::Time acquisition_time;
  double angle_min_rad = 0;
  double angle_increment_rad = 0;
  double range_min_m = 0;
  double range_max_m = 0;
  std::vector<float> ranges_m;
  std::vector<float> intensities;        // empty or one per beam
  std::vector<float> beam_time_offset_s;  // empty or one per beam, from acquisition_time

  double BeamAngle(size_t i) const {
    return angle_min_rad + static_cast<double>(i) * angle_increment_rad;
  }
  bool IsValidRange(float r) const {
    return std::isfinite(r) && r > range_min_m && r < range_max_m;
  }
};

// A valid return as a point in the scan frame.
struct ScanPoint {
  int beam = 0;     // index into ranges_m
  float range = 0;  // metres
  double x = 0;
  double y = 0;
};

// Every valid return of `scan` in beam order.
std::vector<ScanPoint> ValidPoints(const LaserScan& scan);

}  // namespace legd
