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
      if (ox >= 0 && ox < n_)
        moved[static_cast<size_t>(y) * n_ + x] = cells_[static_cast<size_t>(oy) * n_ + ox];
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
  // would otherwise mark its cell free every scan. Stamps mark this scan's
  // cells without clearing a grid-sized array per scan: for scan k, 4k+1 a
  // cell the fan lowered, 4k+2 one holding a return, 4k+3 a marked one.
  if (stamp_.size() != cells_.size() || scans_ >= UINT32_MAX / 4 - 1) {
    stamp_.assign(cells_.size(), 0);
    scans_ = 0;
  }
  ++scans_;
  const uint32_t lowered = 4 * scans_ + 1, seen = 4 * scans_ + 2, marked = 4 * scans_ + 3;
  // In cell units: the sensor, each return, and its reach point a cell short
  // of the return (rays cleared the cells they passed up to there), within
  // max_ray. A return that is not finite breaks the fan there.
  const double to_cells = 1 / res_;
  const double fx0 = (sx - origin_x_) * to_cells, fy0 = (sy - origin_y_) * to_cells;
  const double max_reach = std::max(0.0, max_ray_m * to_cells);
  hit_cells_.clear();
  fan_.clear();
  bool broken = false;
  for (const Return& r : returns) {
    const double dx = (r.x - sx) * to_cells, dy = (r.y - sy) * to_cells;
    if (!std::isfinite(dx) || !std::isfinite(dy)) {
      broken = true;
      continue;
    }
    const double fx = fx0 + dx, fy = fy0 + dy;
    if (fx >= 0 && fy >= 0 && fx < n_ && fy < n_) {
      const size_t c = static_cast<size_t>(fy) * n_ + static_cast<size_t>(fx);
      if (stamp_[c] != marked) {
        stamp_[c] = r.mark_hit ? marked : seen;
        if (r.mark_hit) hit_cells_.push_back(c);
      }
    }
    const double len = std::sqrt(dx * dx + dy * dy);
    const double scale = len > 0 ? std::clamp(len - 1, 0.0, max_reach) / len : 0.0;
    fan_.push_back({fx0 + dx * scale, fy0 + dy * scale, r.joined && !broken});
    broken = false;
  }
  if (broken && !fan_.empty()) fan_.front().joined = false;  // the turn's seam was not finite
  const std::vector<float>& crossing = BeamsCrossingTable(max_reach);
  const double inc = std::abs(beam_increment_rad);
  const double per_radian = inc > 0 ? 1 / inc : 0.0,
               all_beams = std::max(1.0, 2 * M_PI * per_radian);
  const float low = static_cast<float>(-clamp_), high = static_cast<float>(clamp_);
  auto lower = [&](float* c, double beams) {
    *c = std::clamp(*c + static_cast<float>(free_ * beams), low, high);
  };
  raster_.Fill(
      fx0, fy0, fan_, n_,
      [&](int row, int begin, int end) {
        const size_t base = static_cast<size_t>(row) * n_;
        const double dy = row + 0.5 - fy0;
        for (int ix = begin; ix < end; ++ix) {
          if (stamp_[base + ix] >= seen) continue;
          const double dx = ix + 0.5 - fx0;
          const double d2 = dx * dx + dy * dy;
          const double per_inc =
              d2 < crossing.size() ? crossing[static_cast<size_t>(d2)] : kMeanWidth / std::sqrt(d2);
          lower(&cells_[base + ix], std::clamp(per_inc * per_radian, 1.0, all_beams));
          stamp_[base + ix] = lowered;
        }
      },
      [&](int row, int begin, int end) {
        // A lone return's ray is one beam: once for each cell it touches
        // outside the fan (where the fan's estimate counted it already).
        const size_t base = static_cast<size_t>(row) * n_;
        for (int ix = begin; ix < end; ++ix) {
          if (stamp_[base + ix] < lowered) lower(&cells_[base + ix], 1.0);
        }
      });
  for (size_t c : hit_cells_) Add(static_cast<int>(c % n_), static_cast<int>(c / n_), hit_);
}

// Each beam crossing a cell is a look at it. At r cells from the sensor a
// cell spans 4/pi / r radians on average over the directions it is seen
// from (between 1/r face-on and sqrt 2 / r across its diagonal), so about
// 4/pi / (r · increment) beams cross it — hundreds next to an R2000, one or
// less far away; never fewer than one nor more than a whole turn's beams.
// The radians are tabled by squared distance in cells, so the fill takes no
// root per cell; the table covers the rays' reach and at most 1 024 cells.
const std::vector<float>& OccupancyGrid::BeamsCrossingTable(double max_reach) {
  const double reach = std::min({max_reach + 2, 1.5 * n_ + 2, 1024.0});
  const size_t size = static_cast<size_t>(reach * reach) + 1;
  if (crossing_table_.size() == size) return crossing_table_;
  crossing_table_.resize(size);
  for (size_t d2 = 0; d2 < size; ++d2) {
    // The middle of the bin [d2, d2 + 1).
    crossing_table_[d2] = static_cast<float>(kMeanWidth / std::sqrt(static_cast<double>(d2) + 0.5));
  }
  return crossing_table_;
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
