#pragma once

#include <vector>

#include "base/laser_scan.h"

namespace legd::perception {

// A segment of a scan: valid points in beam order.
struct PointCluster {
  std::vector<ScanPoint> points;
  double mean_x = 0;
  double mean_y = 0;

  int first_beam() const { return points.empty() ? -1 : points.front().beam; }
  int last_beam() const { return points.empty() ? -1 : points.back().beam; }
};

// Recomputes mean_x/mean_y from the points.
void UpdateMean(PointCluster* cluster);

}  // namespace legd::perception
