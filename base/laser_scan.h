#pragma once

#include <algorithm>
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
  std::vector<float> intensities;         // empty or one per beam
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

// Calls visit(i, cos, sin) for every beam i of `scan` in order, with the
// beam's direction. Each block of 64 beams starts from its exact angle and
// turns by the increment beam after beam, which bounds the rounding drift far
// below a micrometre at 30 m. The turning is a chain of dependent
// multiplications, so four blocks turn side by side into a small buffer (the
// same arithmetic in the same order for every beam, so the same values as
// one block after another, in a fraction of the time).
template <typename Visit>
void ForEachBeamDirection(const LaserScan& scan, Visit visit) {
  constexpr size_t kBlock = 64, kLanes = 4, kGroup = kBlock * kLanes;
  const size_t n = scan.ranges_m.size();
  const double cd = std::cos(scan.angle_increment_rad), sd = std::sin(scan.angle_increment_rad);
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
    for (size_t i = group; i < end; ++i) visit(i, dc[i - group], ds[i - group]);
  }
}

}  // namespace legd
