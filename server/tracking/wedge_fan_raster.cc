#include "server/tracking/wedge_fan_raster.h"

#include <algorithm>
#include <cmath>

namespace legd::tracking {

// The fan's outline is a set of closed loops: a chain of joined vertices runs
// from the sensor out along the chain and back, or round the sensor when it
// closes a full turn. What the fan covers of the band of row r, projected on
// x, is exact from two parts: where it is inside on the lines y = r and
// y = r + 1 (the even-odd rule on the edges crossing them), and the x extent
// of every edge within the band (a point inside moved up within the band
// either reaches the upper line inside or meets an edge).
void WedgeFanRaster::AddEdge(double ax, double ay, double bx, double by, int n) {
  if (ay > by) {
    std::swap(ax, bx);
    std::swap(ay, by);
  }
  const double dxdy = by > ay ? (bx - ax) / (by - ay) : 0.0;
  // Crossings of the lines y = k, half-open so a vertex on a line counts once.
  const int first_line = std::max(0, static_cast<int>(std::ceil(ay)));
  const int end_line = std::min(n + 1, static_cast<int>(std::ceil(by)));
  for (int k = first_line; k < end_line; ++k) {
    auto& c = line_crossings_[k];
    if (c.empty()) lines_touched_.push_back(k);
    c.push_back(ax + (k - ay) * dxdy);
  }
  // The edge's extent within each band it passes.
  const int first_row = std::max(0, static_cast<int>(std::floor(ay)));
  const int last_row = std::min(n - 1, static_cast<int>(std::floor(by)));
  for (int r = first_row; r <= last_row; ++r) {
    const double x0 = r > ay ? ax + (r - ay) * dxdy : ax;
    const double x1 = r + 1 < by ? ax + (r + 1 - ay) * dxdy : bx;
    auto& ranges = row_ranges_[r];
    if (ranges.empty()) rows_touched_.push_back(r);
    ranges.emplace_back(std::min(x0, x1), std::max(x0, x1));
  }
}

void WedgeFanRaster::Fill(double sx, double sy, const std::vector<Vertex>& fan, int n,
                          absl::FunctionRef<void(int, int, int)> span) {
  if (fan.empty() || n <= 0) return;
  if (static_cast<int>(row_ranges_.size()) != n) {
    row_ranges_.assign(n, {});
    line_crossings_.assign(n + 1, {});
  }
  const size_t m = fan.size();
  for (size_t i = 0; i < m; ++i) {
    const Vertex& v = fan[i];
    const Vertex& prev = fan[i == 0 ? m - 1 : i - 1];
    if (v.joined) {
      AddEdge(prev.x, prev.y, v.x, v.y, n);
    } else {  // the previous chain returns to the sensor and this one leaves it
      AddEdge(prev.x, prev.y, sx, sy, n);
      AddEdge(sx, sy, v.x, v.y, n);
    }
  }
  // Inside stretches of each line go to the rows above and below it.
  for (int k : lines_touched_) {
    auto& c = line_crossings_[k];
    std::sort(c.begin(), c.end());
    for (int r : {k - 1, k}) {
      if (r < 0 || r >= n) continue;
      auto& ranges = row_ranges_[r];
      for (size_t i = 0; i + 1 < c.size(); i += 2) {
        if (ranges.empty()) rows_touched_.push_back(r);
        ranges.emplace_back(c[i], c[i + 1]);
      }
    }
    c.clear();
  }
  lines_touched_.clear();
  std::sort(rows_touched_.begin(), rows_touched_.end());
  rows_touched_.erase(std::unique(rows_touched_.begin(), rows_touched_.end()), rows_touched_.end());
  for (int r : rows_touched_) {
    auto& ranges = row_ranges_[r];
    std::sort(ranges.begin(), ranges.end());
    // Merged as runs of cells, so a cell two ranges share comes once.
    int run_begin = 0, run_end = 0;
    for (const auto& [x0, x1] : ranges) {
      const int b = std::max(0, static_cast<int>(std::floor(x0)));
      const int e = std::min(n, static_cast<int>(std::floor(x1)) + 1);
      if (b >= e) continue;
      if (b > run_end) {
        if (run_begin < run_end) span(r, run_begin, run_end);
        run_begin = b;
      }
      run_end = std::max(run_end, e);
    }
    if (run_begin < run_end) span(r, run_begin, run_end);
    ranges.clear();
  }
  rows_touched_.clear();
}

}  // namespace legd::tracking
