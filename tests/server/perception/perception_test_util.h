#pragma once

#include <cmath>
#include <vector>

#include "base/laser_scan.h"
#include "legd/v1/perception.pb.h"
#include "server/perception/point_cluster.h"

namespace legd::perception::testing {

// A cluster from explicit points (beams numbered from `first_beam`).
inline PointCluster ClusterOf(const std::vector<std::pair<double, double>>& xy,
                              int first_beam = 10) {
  PointCluster c;
  int beam = first_beam;
  for (const auto& [x, y] : xy) {
    c.points.push_back({beam++, static_cast<float>(std::hypot(x, y)), x, y});
  }
  UpdateMean(&c);
  return c;
}

// A scan of `n` beams over [angle_min, angle_min + n * inc) with every range
// set to `fill` (+inf: no return within range).
inline LaserScan EmptyScan(int n, double angle_min, double inc, float fill = INFINITY) {
  LaserScan s;
  s.angle_min_rad = angle_min;
  s.angle_increment_rad = inc;
  s.range_min_m = 0.05;
  s.range_max_m = 30;
  s.ranges_m.assign(n, fill);
  return s;
}

// Sets the ranges of the beams that hit a circle of radius r centred at (cx, cy).
inline void AddCircle(LaserScan* s, double cx, double cy, double r) {
  for (size_t i = 0; i < s->ranges_m.size(); ++i) {
    const double a = s->BeamAngle(i);
    const double dx = std::cos(a), dy = std::sin(a);
    const double b = dx * cx + dy * cy;
    const double disc = b * b - (cx * cx + cy * cy - r * r);
    if (disc < 0) continue;
    const double t = b - std::sqrt(disc);
    if (t > 0 && (!std::isfinite(s->ranges_m[i]) || t < s->ranges_m[i])) {
      s->ranges_m[i] = static_cast<float>(t);
    }
  }
}

// leg_tracker's segmentation (0.13 m), clusters of at least `min_points`,
// any size and range otherwise.
inline v1::SegmentationConfig LegSegmentation(uint32_t min_points = 3) {
  v1::SegmentationConfig s;
  s.set_cluster_distance_m(0.13);
  s.set_min_points(min_points);
  s.set_max_points(100000);
  s.set_max_detection_distance_m(30);
  return s;
}

}  // namespace legd::perception::testing
