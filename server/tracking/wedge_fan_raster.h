#pragma once

#include <utility>
#include <vector>

#include "absl/functional/function_ref.h"

namespace legd::tracking {

// Rasterises the free space a range scan saw: the union of the wedges between
// the sensor and the reach points of neighbouring beams, as runs of the grid
// cells the wedges touch (a ray crossing a corner of a cell looked at it),
// and the rays of lone returns (neither neighbour there) apart. A cell of the
// fan is produced once however many beams cross it, so the cost is the area
// seen plus its outline, where tracing every ray costs beams × range (576 000
// samples for an R2000 scan on a 0.1 m map).
class WedgeFanRaster {
 public:
  // A reach point in grid-cell units (cell (i, j) spans [i, i+1) × [j, j+1)).
  // `joined` says its beam neighbours the previous vertex's, so the wedge
  // between them is free; for the first vertex it means the scan closes a
  // full turn onto the last. Vertices are finite, in beam order and span at
  // most one turn, so the wedges do not overlap.
  struct Vertex {
    double x = 0, y = 0;
    bool joined = false;
  };

  using SpanFn = absl::FunctionRef<void(int row, int begin, int end)>;

  // Calls wedge_span(row, begin, end) for the cells [begin, end) of `row`
  // that the wedges touch, each cell once, then ray_span for the cells each
  // lone return's ray touches, once per ray; clipped to an n × n grid.
  void Fill(double sensor_x, double sensor_y, const std::vector<Vertex>& fan, int n,
            SpanFn wedge_span, SpanFn ray_span);

 private:
  void AddEdge(double ax, double ay, double bx, double by, int n);

  std::vector<std::vector<double>> line_crossings_;                 // per line y = k
  std::vector<std::vector<std::pair<double, double>>> row_ranges_;  // per row, x ranges
  std::vector<int> lines_touched_, rows_touched_;
};

}  // namespace legd::tracking
