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

void OccupancyGrid::Integrate(double sx, double sy, const std::vector<double>& xs,
                              const std::vector<double>& ys, const std::vector<bool>& mark_hit,
                              double max_ray_m) {
  // Cells holding a return of this scan are not cleared by it: at a few
  // metres neighbouring rays pass within centimetres of a thin chair leg and
  // would otherwise mark its cell free every scan.
  std::vector<size_t> hit_cells;
  std::vector<bool> hit_now(cells_.size(), false);
  for (size_t k = 0; k < xs.size(); ++k) {
    int ix, iy;
    if (!Cell(xs[k], ys[k], &ix, &iy)) continue;
    const size_t c = static_cast<size_t>(iy) * n_ + ix;
    hit_now[c] = true;
    if (mark_hit[k]) hit_cells.push_back(c);
  }
  // Samples are walked in cell units from the sensor's cell position, so a
  // step costs two multiply-adds and no division.
  const double fx0 = (sx - origin_x_) / res_, fy0 = (sy - origin_y_) / res_;
  for (size_t k = 0; k < xs.size(); ++k) {
    const double dx = xs[k] - sx, dy = ys[k] - sy;
    const double len = std::hypot(dx, dy);
    // Free space up to one cell before the return, sampled at half a cell.
    const double reach = std::min(len - res_, max_ray_m);
    const int steps = static_cast<int>(reach / (0.5 * res_));
    const double step_x = 0.5 * dx / len, step_y = 0.5 * dy / len;  // cells per sample
    size_t last = cells_.size();
    for (int s = 1; s <= steps; ++s) {
      const double fx = fx0 + s * step_x, fy = fy0 + s * step_y;
      if (!(fx >= 0 && fy >= 0 && fx < n_ && fy < n_)) break;
      const int ix = static_cast<int>(fx), iy = static_cast<int>(fy);
      const size_t c = static_cast<size_t>(iy) * n_ + ix;
      if (c == last) continue;
      last = c;
      if (!hit_now[c]) Add(ix, iy, free_);
    }
  }
  std::sort(hit_cells.begin(), hit_cells.end());
  hit_cells.erase(std::unique(hit_cells.begin(), hit_cells.end()), hit_cells.end());
  for (size_t c : hit_cells) Add(static_cast<int>(c % n_), static_cast<int>(c / n_), hit_);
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
