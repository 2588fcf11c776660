#include "server/tracking/occupancy_grid.h"

#include <algorithm>
#include <cmath>

namespace legd::tracking {

OccupancyGrid::OccupancyGrid(double res, double size, double hit, double free, double clamp)
    : res_(res),
      n_(std::max(4, static_cast<int>(std::ceil(size / res)))),
      hit_(hit),
      free_(free),
      clamp_(clamp),
      cells_(static_cast<size_t>(n_) * n_, 0.0f) {}

bool OccupancyGrid::Cell(double x, double y, int* ix, int* iy) const {
  const double fx = (x - origin_x_) / res_, fy = (y - origin_y_) / res_;
  if (!(fx >= 0 && fy >= 0 && fx < n_ && fy < n_)) return false;
  *ix = static_cast<int>(fx);
  *iy = static_cast<int>(fy);
  return true;
}

void OccupancyGrid::Add(int ix, int iy, double v) {
  float& c = cells_[static_cast<size_t>(iy) * n_ + ix];
  c = static_cast<float>(std::clamp(c + v, -clamp_, clamp_));
}

void OccupancyGrid::Recentre(double sx, double sy) {
  const double half = 0.5 * n_ * res_;
  if (!centred_) {
    origin_x_ = std::floor((sx - half) / res_) * res_;
    origin_y_ = std::floor((sy - half) / res_) * res_;
    centred_ = true;
    return;
  }
  const double cx = origin_x_ + half, cy = origin_y_ + half;
  if (std::abs(sx - cx) < 0.25 * n_ * res_ && std::abs(sy - cy) < 0.25 * n_ * res_) return;
  const int dx = static_cast<int>(std::round((sx - cx) / res_));
  const int dy = static_cast<int>(std::round((sy - cy) / res_));
  std::vector<float> moved(cells_.size(), 0.0f);
  for (int y = 0; y < n_; ++y) {
    const int oy = y + dy;
    if (oy < 0 || oy >= n_) continue;
    for (int x = 0; x < n_; ++x) {
      const int ox = x + dx;
      if (ox >= 0 && ox < n_) moved[static_cast<size_t>(y) * n_ + x] = cells_[static_cast<size_t>(oy) * n_ + ox];
    }
  }
  cells_.swap(moved);
  origin_x_ += dx * res_;
  origin_y_ += dy * res_;
}

void OccupancyGrid::Integrate(double sx, double sy, const std::vector<Return>& returns,
                              double beam_increment_rad, double max_ray_m) {
  // Cells holding a return of this scan are not cleared by it: at a few
  // metres neighbouring rays pass within centimetres of a thin chair leg and
  // would otherwise mark its cell free every scan.
  // Stamps mark this scan's cells without clearing a grid-sized array per
  // scan: 2k+1 holds a return of scan k, 2k+2 also a marked one.
  if (return_stamp_.size() != cells_.size() || scans_ >= UINT32_MAX / 2 - 1) {
    return_stamp_.assign(cells_.size(), 0);
    scans_ = 0;
  }
  ++scans_;
  const uint32_t seen = 2 * scans_ - 1, marked = 2 * scans_;
  // In cell units: the sensor, each return, and its reach point a cell short
  // of the return (rays cleared the cells they passed up to there), within
  // max_ray.
  const double to_cells = 1 / res_;
  const double fx0 = (sx - origin_x_) * to_cells, fy0 = (sy - origin_y_) * to_cells;
  const double max_reach = max_ray_m * to_cells;
  hit_cells_.clear();
  fan_.resize(returns.size());
  for (size_t k = 0; k < returns.size(); ++k) {
    const Return& r = returns[k];
    const double dx = (r.x - sx) * to_cells, dy = (r.y - sy) * to_cells;
    const double fx = fx0 + dx, fy = fy0 + dy;
    if (fx >= 0 && fy >= 0 && fx < n_ && fy < n_) {
      const size_t c = static_cast<size_t>(fy) * n_ + static_cast<size_t>(fx);
      if (return_stamp_[c] != marked) {
        return_stamp_[c] = r.mark_hit ? marked : seen;
        if (r.mark_hit) hit_cells_.push_back(c);
      }
    }
    const double len = std::sqrt(dx * dx + dy * dy);
    const double scale = len > 0 ? std::clamp(len - 1, 0.0, max_reach) / len : 0.0;
    fan_[k] = {fx0 + dx * scale, fy0 + dy * scale, r.joined};
  }
  const std::vector<float>& lowering = FreeByDistance(beam_increment_rad, max_reach);
  const float low = static_cast<float>(-clamp_), high = static_cast<float>(clamp_);
  raster_.Fill(fx0, fy0, fan_, n_, [&](int row, int begin, int end) {
    const size_t base = static_cast<size_t>(row) * n_;
    const double dy = row + 0.5 - fy0;
    for (int ix = begin; ix < end; ++ix) {
      if (return_stamp_[base + ix] >= seen) continue;
      const double dx = ix + 0.5 - fx0;
      const size_t d2 = std::min(static_cast<size_t>(dx * dx + dy * dy), lowering.size() - 1);
      float& c = cells_[base + ix];
      c = std::clamp(c + lowering[d2], low, high);
    }
  });
  for (size_t c : hit_cells_) Add(static_cast<int>(c % n_), static_cast<int>(c / n_), hit_);
}

// Each beam crossing a cell is a look at it: at r cells from the sensor a
// cell spans about 1 / r radians, so 1 / (r · increment) beams cross it —
// dozens next to the sensor, one or less far away. Tabled by squared
// distance in cells, so the fill takes no root per cell.
const std::vector<float>& OccupancyGrid::FreeByDistance(double increment_rad, double max_reach) {
  const double inc = std::abs(increment_rad);
  const size_t size = static_cast<size_t>((max_reach + 2) * (max_reach + 2)) + 1;
  if (inc == free_table_increment_ && free_table_.size() == size) return free_table_;
  free_table_increment_ = inc;
  free_table_.resize(size);
  const double all_beams = inc > 0 ? 2 * M_PI / inc : 1.0;
  for (size_t d2 = 0; d2 < size; ++d2) {
    const double r = std::sqrt(static_cast<double>(d2) + 0.5);  // the middle of [d2, d2 + 1)
    const double beams = inc > 0 ? std::clamp(4 / M_PI / (r * inc), 1.0, all_beams) : 1.0;
    free_table_[d2] = static_cast<float>(free_ * beams);
  }
  return free_table_;
}

double OccupancyGrid::LogOdds(double x, double y) const {
  int ix, iy;
  return Cell(x, y, &ix, &iy) ? cells_[static_cast<size_t>(iy) * n_ + ix] : 0.0;
}

double OccupancyGrid::MaxLogOdds(double x, double y, double radius) const {
  const int r = static_cast<int>(std::ceil(radius / res_));
  int cx, cy;
  if (!Cell(x, y, &cx, &cy)) return 0.0;
  double best = -clamp_;
  for (int iy = std::max(0, cy - r); iy <= std::min(n_ - 1, cy + r); ++iy) {
    for (int ix = std::max(0, cx - r); ix <= std::min(n_ - 1, cx + r); ++ix) {
      best = std::max(best, static_cast<double>(cells_[static_cast<size_t>(iy) * n_ + ix]));
    }
  }
  return best;
}

}  // namespace legd::tracking
