#include "tools/train/recording_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace legd::train {
namespace {

uint64_t TileKey(int64_t tx, int64_t ty) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(tx)) << 32) | static_cast<uint32_t>(ty);
}

int64_t FloorDiv(int64_t a, int64_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

RecordingMap::Place RecordingMap::Locate(int64_t ix, int64_t iy) {
  const int64_t tx = FloorDiv(ix, kTile), ty = FloorDiv(iy, kTile);
  return {TileKey(tx, ty), static_cast<size_t>((iy - ty * kTile) * kTile + (ix - tx * kTile))};
}

RecordingMap::RecordingMap(double resolution_m, double max_ray_m)
    : res_(resolution_m), max_ray_m_(max_ray_m) {}

RecordingMap::Cell* RecordingMap::Touch(int64_t ix, int64_t iy) {
  const Place at = Locate(ix, iy);
  // A ray stays in one tile for many cells: look the map up on leaving it.
  if (last_tile_ == nullptr || at.key != last_key_) {
    auto& tile = tiles_[at.key];
    if (!tile) tile = std::make_unique<Tile>();
    last_key_ = at.key;
    last_tile_ = tile.get();
  }
  return &(*last_tile_)[at.offset];
}

RecordingMap::Counts RecordingMap::At(double x, double y) const {
  const Place at = Locate(Index(x), Index(y));
  const auto it = tiles_.find(at.key);
  if (it == tiles_.end()) return {};
  return (*it->second)[at.offset].counts;
}

void RecordingMap::Pass(double x0, double y0, double x1, double y1) {
  // Amanatides & Woo's traversal: every cell the segment crosses, in order.
  int64_t ix = Index(x0), iy = Index(y0);
  const int64_t ex = Index(x1), ey = Index(y1);
  const double dx = x1 - x0, dy = y1 - y0;
  const int sx = dx > 0 ? 1 : -1, sy = dy > 0 ? 1 : -1;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double step_x = dx != 0 ? res_ / std::abs(dx) : kInf,
               step_y = dy != 0 ? res_ / std::abs(dy) : kInf;
  double next_x = dx != 0 ? ((sx > 0 ? (ix + 1) * res_ : ix * res_) - x0) / dx : kInf;
  double next_y = dy != 0 ? ((sy > 0 ? (iy + 1) * res_ : iy * res_) - y0) / dy : kInf;
  // A bound on the steps guards against rounding ever missing the end cell.
  for (int64_t left = std::abs(ex - ix) + std::abs(ey - iy); left > 0; --left) {
    Cell* c = Touch(ix, iy);
    if (c->stamp != scans_) {  // neither hit nor passed by this scan yet
      c->stamp = scans_;
      ++c->counts.passes;
    }
    if (next_x < next_y) {
      ix += sx;
      next_x += step_x;
    } else {
      iy += sy;
      next_y += step_y;
    }
    if (ix == ex && iy == ey) break;
  }
}

void RecordingMap::Add(const LaserScan& scan, const Rigid2& pose) {
  ++scans_;
  std::vector<std::pair<double, double>> returns;
  returns.reserve(scan.ranges_m.size());
  // The hits first, so that a cell holding a return is never also passed.
  std::vector<std::pair<double, double>> free_ends;
  // No echo is free only as far as the laser could have seen.
  const double reach = std::min(max_ray_m_, scan.range_max_m > 0 ? scan.range_max_m : max_ray_m_);
  ForEachBeamDirection(scan, [&](size_t i, double c, double s) {
    const float r = scan.ranges_m[i];
    double x = 0, y = 0;
    // No echo (+inf, REP 117) and returns beyond the reach are free space
    // as far as the reach; NaN (a lost point) is nothing.
    if ((r == std::numeric_limits<float>::infinity() || (scan.IsValidRange(r) && r > max_ray_m_))) {
      pose.Apply(reach * c, reach * s, &x, &y);
      free_ends.emplace_back(x, y);
      return;
    }
    if (!scan.IsValidRange(r)) return;
    pose.Apply(r * c, r * s, &x, &y);
    returns.emplace_back(x, y);
    Cell* cell = Touch(Index(x), Index(y));
    if (cell->stamp == scans_) return;
    cell->stamp = scans_;
    ++cell->counts.hits;
  });
  for (const auto& [x, y] : free_ends) Pass(pose.x, pose.y, x, y);
  for (const auto& [x, y] : returns) Pass(pose.x, pose.y, x, y);
}

}  // namespace legd::train
