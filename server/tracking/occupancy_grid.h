#pragma once

#include <cstdint>
#include <vector>

namespace legd::tracking {

// A local log-odds occupancy grid in the fixed (odometry) frame, square,
// centred near the sensor and re-centred when the sensor moves away, as
// leg_tracker's local map. Hits raise a cell, rays passing through lower it,
// both clamped, so a moved chair is forgotten in a few scans. Cells never
// observed are 0 (unknown).
class OccupancyGrid {
 public:
  OccupancyGrid(double resolution_m, double size_m, double hit, double free, double clamp);

  // Keeps the sensor in the inner half of the grid (shifting the contents).
  void Recentre(double sensor_x, double sensor_y);
  // Integrates one scan: rays from the sensor to each point (traced up to
  // max_ray_m, the last cell excluded), then the hit points.
  void Integrate(double sensor_x, double sensor_y, const std::vector<double>& xs,
                 const std::vector<double>& ys, const std::vector<bool>& mark_hit,
                 double max_ray_m);
  // Log-odds at a point; 0 outside the grid.
  double LogOdds(double x, double y) const;
  // The largest log-odds within `radius_m` of a point (a cluster's footprint).
  double MaxLogOdds(double x, double y, double radius_m) const;

 private:
  bool Cell(double x, double y, int* ix, int* iy) const;
  void Add(int ix, int iy, double v);

  double res_;
  int n_;
  double hit_, free_, clamp_;
  double origin_x_ = 0, origin_y_ = 0;  // world position of cell (0, 0)'s corner
  bool centred_ = false;
  std::vector<float> cells_;
};

}  // namespace legd::tracking
