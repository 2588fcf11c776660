#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "server/tracking/wedge_fan_raster.h"

namespace legd::tracking {

// A local log-odds occupancy grid in the fixed (odometry) frame, square,
// centred near the sensor and re-centred when the sensor moves away, as
// leg_tracker's local map. Hits raise a cell, beams passing through lower it,
// both clamped, so a moved chair is forgotten in a few scans.
// Cells never observed are 0 (unknown).
class OccupancyGrid {
 public:
  OccupancyGrid(double resolution_m, double size_m, double hit, double free, double clamp);

  // Keeps the sensor in the inner half of the grid (shifting the contents).
  void Recentre(double sensor_x, double sensor_y);
  // A return of the scan in the fixed frame, in beam order. `joined`: its
  // beam neighbours the previous return's (for the first return: the scan
  // closes a full turn onto the last), so the wedge between is seen too;
  // across missing returns only the rays themselves were.
  struct Return {
    double x = 0, y = 0;
    bool mark_hit = true;
    bool joined = false;
  };
  // Integrates one scan: the cells the space seen between the sensor and
  // the returns touches (up to max_ray_m and a cell short of each return)
  // lose free log-odds once for each beam estimated to cross them — from
  // the cell's angular width over the beam increment, at least one, and one
  // along the ray of a lone return — then the cells of marked returns gain
  // hit log-odds. A cell holding any return of this scan is not cleared by
  // it. Returns that are not finite are skipped.
  void Integrate(double sensor_x, double sensor_y, const std::vector<Return>& returns,
                 double beam_increment_rad, double max_ray_m);
  // Log-odds at a point; 0 outside the grid.
  double LogOdds(double x, double y) const;
  // The largest log-odds within `radius_m` of a point (a cluster's footprint).
  double MaxLogOdds(double x, double y, double radius_m) const;

 private:
  bool Cell(double x, double y, int* ix, int* iy) const;
  const std::vector<float>& BeamsCrossingTable(double max_reach_cells);
  // A unit cell's mean angular width at unit distance, over directions.
  static constexpr double kMeanWidth = 4 / M_PI;
  void Add(int ix, int iy, double v);

  double res_;
  int n_;
  double hit_, free_, clamp_;
  double origin_x_ = 0, origin_y_ = 0;  // world position of cell (0, 0)'s corner
  bool centred_ = false;
  std::vector<float> cells_;
  // Scratch of Integrate: what the latest scan did to each cell.
  std::vector<uint32_t> stamp_;
  uint32_t scans_ = 0;
  std::vector<size_t> hit_cells_;
  std::vector<float> crossing_table_;  // radians a cell spans, by squared distance in cells
  std::vector<WedgeFanRaster::Vertex> fan_;
  WedgeFanRaster raster_;
};

}  // namespace legd::tracking
