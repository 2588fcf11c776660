#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <memory>

#include "absl/container/flat_hash_map.h"
#include "base/laser_scan.h"
#include "base/rigid2.h"

namespace legd::train {

// What a whole recording saw of each cell of the fixed (odometry) frame: in
// how many scans the cell held a return, and in how many a beam passed
// through it. Unlike the tracker's local map (occupancy_grid.h), which
// forgets so that it follows a changing room, this one keeps everything, so
// that after the last scan it can say which cells were occupied for the whole
// recording (walls, furniture) and which were free most of the time (where
// people walked). Unbounded in extent: cells live in tiles created on first
// touch.
class RecordingMap {
 public:
  struct Counts {
    uint32_t hits = 0;    // scans with a return in the cell
    uint32_t passes = 0;  // scans with a beam through the cell and no return in it
  };

  // `max_ray_m`: beams count as passing through cells up to this far (and
  // returns farther away are left out), since a long ray's angular error
  // crosses cells it never saw.
  RecordingMap(double resolution_m, double max_ray_m);

  // One scan, the sensor at `pose` in the fixed frame. Each cell counts at
  // most once per scan; a cell holding a return of the scan is a hit and no
  // pass for it. Invalid and non-finite ranges add nothing.
  void Add(const LaserScan& scan, const Rigid2& pose);

  Counts At(double x, double y) const;
  int scans() const { return scans_; }
  double resolution_m() const { return res_; }

 private:
  static constexpr int kTile = 32;
  struct Cell {
    Counts counts;
    uint32_t stamp = 0;  // the last scan (1-based) that counted this cell
  };
  using Tile = std::array<Cell, kTile * kTile>;
  // A cell's tile and its place in it.
  struct Place {
    uint64_t key;
    size_t offset;
  };
  static Place Locate(int64_t ix, int64_t iy);
  // The cell index along one axis of a coordinate.
  int64_t Index(double v) const { return static_cast<int64_t>(std::floor(v / res_)); }
  Cell* Touch(int64_t ix, int64_t iy);
  // Every cell the segment from (x0, y0) to (x1, y1) crosses, the last one
  // excluded, counted as passed unless this scan already hit it.
  void Pass(double x0, double y0, double x1, double y1);

  double res_;
  double max_ray_m_;
  uint32_t scans_ = 0;
  absl::flat_hash_map<uint64_t, std::unique_ptr<Tile>> tiles_;  // the Tile objects never move
  uint64_t last_key_ = 0;
  Tile* last_tile_ = nullptr;
};

}  // namespace legd::train
