#include "server/tracking/wedge_fan_raster.h"

#include <algorithm>
#include <cmath>

namespace legd::tracking {
namespace {

// A coordinate as a cell or line index within [lo, hi], clamped in double
// first so that no far vertex overflows the conversion.
int Index(double v, int lo, int hi) {
  return static_cast<int>(std::clamp(v, static_cast<double>(lo), static_cast<double>(hi)));
}

// Calls extent(row, x0, x1) with the x range of segment a–b within each row
// band [row, row + 1) it passes, rows clipped to [0, n).
template <typename Extent>
void ForEachRowExtent(double ax, double ay, double bx, double by, int n, Extent extent) {
  if (ay > by) {
    std::swap(ax, bx);
    std::swap(ay, by);
  }
  const double dxdy = by > ay ? (bx - ax) / (by - ay) : 0.0;
  const int first_row = Index(std::floor(ay), 0, n);
  const int last_row = Index(std::floor(by), -1, n - 1);
  for (int r = first_row; r <= last_row; ++r) {
    const double x0 = r > ay ? ax + (r - ay) * dxdy : ax;
    const double x1 = r + 1 < by ? ax + (r + 1 - ay) * dxdy : bx;
    extent(r, std::min(x0, x1), std::max(x0, x1));
  }
}

// The cells [begin, end) of a row a range [x0, x1] touches, clipped.
std::pair<int, int> Cells(double x0, double x1, int n) {
  return {Index(std::floor(x0), 0, n), Index(std::floor(x1) + 1, 0, n)};
}

}  // namespace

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
  // Crossings of the lines y = k, half-open so a vertex on a line counts once.
  const double dxdy = by > ay ? (bx - ax) / (by - ay) : 0.0;
  const int first_line = Index(std::ceil(ay), 0, n + 1);
  const int end_line = Index(std::ceil(by), 0, n + 1);
  for (int k = first_line; k < end_line; ++k) {
    auto& c = line_crossings_[k];
    if (c.empty()) lines_touched_.push_back(k);
    c.push_back(ax + (k - ay) * dxdy);
  }
  ForEachRowExtent(ax, ay, bx, by, n, [&](int r, double x0, double x1) {
    auto& ranges = row_ranges_[r];
    if (ranges.empty()) rows_touched_.push_back(r);
    ranges.emplace_back(x0, x1);
  });
}

void WedgeFanRaster::Fill(double sx, double sy, const std::vector<Vertex>& fan, int n,
                          SpanFn wedge_span, SpanFn ray_span) {
  if (fan.empty() || n <= 0) return;
  if (static_cast<int>(row_ranges_.size()) != n) {
    row_ranges_.assign(n, {});
    line_crossings_.assign(n + 1, {});
  }
  const size_t m = fan.size();
  std::vector<size_t> lone;
  for (size_t i = 0; i < m; ++i) {
    const Vertex& v = fan[i];
    const Vertex& prev = fan[i == 0 ? m - 1 : i - 1];
    const bool next_joined = fan[i + 1 == m ? 0 : i + 1].joined;
    if (v.joined) {
      AddEdge(prev.x, prev.y, v.x, v.y, n);
    } else if (!next_joined) {
      lone.push_back(i);  // no wedge either side: its ray alone
    } else {              // the previous chain has returned to the sensor; this one leaves it
      AddEdge(sx, sy, v.x, v.y, n);
    }
    if (v.joined && !next_joined) AddEdge(v.x, v.y, sx, sy, n);  // the chain's end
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
      const auto [b, e] = Cells(x0, x1, n);
      if (b >= e) continue;
      if (b > run_end) {
        if (run_begin < run_end) wedge_span(r, run_begin, run_end);
        run_begin = b;
      }
      run_end = std::max(run_end, e);
    }
    if (run_begin < run_end) wedge_span(r, run_begin, run_end);
    ranges.clear();
  }
  rows_touched_.clear();
  for (size_t i : lone) {
    ForEachRowExtent(sx, sy, fan[i].x, fan[i].y, n, [&](int r, double x0, double x1) {
      const auto [b, e] = Cells(x0, x1, n);
      if (b < e) ray_span(r, b, e);
    });
  }
}

}  // namespace legd::tracking
