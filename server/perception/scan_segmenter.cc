#include "server/perception/scan_segmenter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace legd::perception {

void UpdateMean(PointCluster* c) {
  double sx = 0, sy = 0;
  for (const auto& p : c->points) {
    sx += p.x;
    sy += p.y;
  }
  const double n = std::max<size_t>(c->points.size(), 1);
  c->mean_x = sx / n;
  c->mean_y = sy / n;
}

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kAll = std::numeric_limits<int>::max();

double Dist2(const ScanPoint& a, const ScanPoint& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

// How many beams from a point at `range` another point within `distance_m`
// of it can be: asin(d / r) / |increment|, everything when d >= r (the sensor
// is inside the neighbourhood).
int BeamWindow(double range, double distance_m, double angle_increment_rad) {
  if (distance_m >= range || angle_increment_rad == 0) return kAll;
  const double beams = std::asin(distance_m / range) / std::abs(angle_increment_rad);
  return beams >= kAll ? kAll : static_cast<int>(beams);
}

// A run of consecutive points (index order) in one cluster, and which.
struct Piece {
  int begin, end;  // point indices, [begin, end)
  int cluster;
};

// A scan cut into clusters: pieces in index order, clusters numbered in the
// order of their first points.
struct Labels {
  std::vector<Piece> pieces;
  int count = 0;
};

// Union-find over segment indices, with path halving.
class Components {
 public:
  explicit Components(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void Join(int a, int b) { parent_[Find(a)] = Find(b); }

 private:
  std::vector<int> parent_;
};

// leg_tracker's ScanProcessor::splitConnected, computed in near-linear time.
//
// What it computes: a cluster starts at the first unassigned point (in beam
// order) and takes every unassigned point p that some member q reaches, where
// q reaches p when p lies strictly within the distance d of q and p.beam <
// q.beam + window(q) (no beam limit when the increment is not positive or the
// neighbourhood covers the sensor). So a cluster is what its first point
// reaches, over points not in earlier clusters. A point reaches every point
// within d behind it, but ahead only those within its window, so reaching is
// mutual except for a point at exactly `window` beams ahead of another.
//
// How: points joined both ways form components that are never split (an
// earlier cluster reaching one of them takes all). Consecutive points usually
// join, so the scan is first cut into segments of consecutive points joined
// both ways; then only the few pairs of segments within a window of each other
// (angularly: a disk of radius d around a point at range r subtends at most
// asin(d / r) from the sensor, which on a full turn includes the far end) are
// compared point by point, joining components on mutual pairs and recording
// the one-way ones. Clusters are the components in order of first point, each
// taking the unassigned components its one-way pairs reach.
class Clustering {
 public:
  Clustering(const std::vector<ScanPoint>& points, double angle_increment_rad, double distance_m)
      : points_(points),
        d_(distance_m),
        d2_(distance_m * distance_m),
        increment_(std::abs(angle_increment_rad)),
        open_ended_(!(angle_increment_rad > 0)),
        turn_beams_(increment_ > 0 ? kTwoPi / increment_ : 0),
        // More than a turn (a scan with both ends of the turn is one): beams
        // a turn apart need not be at the scan's two ends; compare
        // everything (no real LiDAR sends such a scan).
        multi_turn_(!points.empty() && turn_beams_ > 0 &&
                    points.back().beam - points.front().beam > turn_beams_ + 0.5) {
    // W(a) >= 2, so a reaches the next beam, for any range below this.
    if (increment_ > 0 && 2 * increment_ < kTwoPi / 4) {
      next_beam_range_ = distance_m / std::sin(2 * increment_) * (1 - 1e-9);
    }
  }

  Labels Run() {
    Labels labels;
    if (points_.empty()) return labels;
    CutSegments();
    Components components(segments_.size());
    JoinNearbySegments(&components);
    return Assign(&components);
  }

 private:
  struct Segment {
    int begin, end;  // point indices
    double min_range, max_range;
  };
  struct OneWay {
    int from, to;  // segments: a point of `from` reaches one of `to`, not back
  };

  // Whether a reaches b, for b after a (in index order, so in beam order).
  bool ReachesAhead(const ScanPoint& a, const ScanPoint& b) const {
    if (open_ended_) return true;
    if (b.beam - a.beam == 1 && a.range < next_beam_range_) return true;
    const int w = BeamWindow(a.range, d_, increment_);
    return w == kAll || static_cast<long>(b.beam) < static_cast<long>(a.beam) + w;
  }

  // The angular reach of d from a point at `range`, in beams (a bound, with a
  // margin for rounding), or a negative number for "no bound".
  double Reach(double range) const {
    if (d_ >= range || increment_ == 0 || multi_turn_) return -1;
    return std::asin(d_ / range) / increment_ + 2;
  }

  void CutSegments() {
    const double r0 = points_[0].range;
    segments_.push_back({0, 1, r0, r0});
    for (size_t i = 1; i < points_.size(); ++i) {
      const ScanPoint &a = points_[i - 1], &b = points_[i];
      const double r = b.range;
      if (Dist2(a, b) < d2_ && ReachesAhead(a, b)) {
        Segment& s = segments_.back();
        s.end = static_cast<int>(i) + 1;
        s.min_range = std::min(s.min_range, r);
        s.max_range = std::max(s.max_range, r);
      } else {
        segments_.push_back({static_cast<int>(i), static_cast<int>(i) + 1, r, r});
      }
    }
  }

  // Whether no point with a range in [lo, hi] can lie within the distance of
  // any point of t: |p - q| >= ||p| - |q||, with 1 nm for |p| against the
  // range, rounded.
  bool RangesApart(double lo, double hi, const Segment& t) const {
    constexpr double kRangeSlack = 1e-9;
    return t.min_range - hi >= d_ + kRangeSlack || lo - t.max_range >= d_ + kRangeSlack;
  }

  // Compares the points of segment si (earlier) and ti (later); `wrapped`
  // when ti's beams lie one turn before si's (the scan's seam). `reach` is
  // Reach of si's nearest range, a bound for all its points. Only points
  // within reach of the other segment's beams and ranges are tried.
  void Compare(int si, int ti, double reach, bool wrapped, Components* components) {
    if (components->Find(si) == components->Find(ti)) return;
    const Segment &s = segments_[si], &t = segments_[ti];
    if (RangesApart(s.min_range, s.max_range, t)) return;
    const bool bounded = reach >= 0;
    const int t_first = points_[t.begin].beam, t_last = points_[t.end - 1].beam;
    bool one_way = false;
    int pi = s.begin;
    if (bounded && !wrapped) {
      // The first point of s within reach of t's first beam.
      pi = static_cast<int>(
          std::partition_point(points_.begin() + s.begin, points_.begin() + s.end,
                               [&](const ScanPoint& p) { return p.beam < t_first - reach; }) -
          points_.begin());
    }
    for (; pi < s.end; ++pi) {
      const ScanPoint& p = points_[pi];
      if (bounded && wrapped && p.beam + turn_beams_ - t_last > reach) break;
      if (RangesApart(p.range, p.range, t)) continue;
      for (int k = 0; k < t.end - t.begin; ++k) {
        // Outward from the beam nearest p: forward on t, or backward across the seam.
        const ScanPoint& q = points_[wrapped ? t.end - 1 - k : t.begin + k];
        if (bounded && (wrapped ? p.beam + turn_beams_ - q.beam : q.beam - p.beam) > reach) break;
        if (!(Dist2(p, q) < d2_)) continue;
        if (ReachesAhead(p, q)) {
          components->Join(si, ti);
          return;
        }
        one_way = true;
      }
    }
    if (one_way) one_ways_.push_back({ti, si});
  }

  void JoinNearbySegments(Components* components) {
    const int count = static_cast<int>(segments_.size());
    const int first_beam = points_.front().beam, last_beam = points_.back().beam;
    for (int si = 0; si < count; ++si) {
      const Segment& s = segments_[si];
      const double reach = Reach(s.min_range);
      const int s_last = points_[s.end - 1].beam, s_first = points_[s.begin].beam;
      int ti = si + 1;
      for (; ti < count; ++ti) {
        if (reach >= 0 && points_[segments_[ti].begin].beam > s_last + reach) break;
        Compare(si, ti, reach, false, components);
      }
      // The seam: segments at the end of a turn that lie within reach of this
      // one's first beams, when the scan spans that far - also those just
      // compared forward, whose far end may reach round the turn.
      if (reach < 0 || last_beam - first_beam < turn_beams_ - reach) continue;
      for (int wi = count - 1; wi > si; --wi) {
        if (points_[segments_[wi].end - 1].beam < s_first + turn_beams_ - reach) break;
        Compare(si, wi, reach, true, components);
      }
    }
  }

  Labels Assign(Components* components) {
    const int count = static_cast<int>(segments_.size());
    // The one-way pairs between components, by the reaching one's root.
    std::vector<std::vector<int>> reaches(count);
    for (const OneWay& e : one_ways_)
      reaches[components->Find(e.from)].push_back(components->Find(e.to));
    std::vector<int> cluster_of_root(count, -1);
    Labels labels;
    std::vector<int> stack;
    for (int si = 0; si < count; ++si) {
      const int root = components->Find(si);
      if (cluster_of_root[root] < 0) {
        cluster_of_root[root] = labels.count;
        // The unassigned components this one reaches one way, transitively.
        stack.assign(1, root);
        while (!stack.empty()) {
          const int from = stack.back();
          stack.pop_back();
          for (const int to : reaches[from]) {
            if (cluster_of_root[to] >= 0) continue;
            cluster_of_root[to] = labels.count;
            stack.push_back(to);
          }
        }
        ++labels.count;
      }
      labels.pieces.push_back({segments_[si].begin, segments_[si].end, cluster_of_root[root]});
    }
    return labels;
  }

  const std::vector<ScanPoint>& points_;
  const double d_, d2_, increment_;
  const bool open_ended_;
  const double turn_beams_;
  const bool multi_turn_;
  double next_beam_range_ = 0;
  std::vector<Segment> segments_;
  std::vector<OneWay> one_ways_;
};

Labels EuclideanLabels(const std::vector<ScanPoint>& points, double angle_increment_rad,
                       double distance_m) {
  return Clustering(points, angle_increment_rad, distance_m).Run();
}

Labels JumpDistanceLabels(const std::vector<ScanPoint>& points, double distance_m) {
  const double d2 = distance_m * distance_m;
  Labels labels;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i == 0 || Dist2(points[i - 1], points[i]) > d2) {
      labels.pieces.push_back({static_cast<int>(i), static_cast<int>(i), labels.count++});
    }
    labels.pieces.back().end = static_cast<int>(i) + 1;
  }
  return labels;
}

// The clusters `keep(size, mean_x, mean_y)` accepts, each with its points in
// beam order, in label order.
template <typename Keep>
std::vector<PointCluster> Gather(const std::vector<ScanPoint>& points, const Labels& labels,
                                 Keep keep) {
  struct Sum {
    size_t n = 0;
    double x = 0, y = 0;
    int slot = -1;
  };
  std::vector<Sum> sums(labels.count);
  for (const Piece& piece : labels.pieces) {
    Sum& s = sums[piece.cluster];
    s.n += piece.end - piece.begin;
    for (int i = piece.begin; i < piece.end; ++i) {
      s.x += points[i].x;  // beam order, as UpdateMean adds them
      s.y += points[i].y;
    }
  }
  std::vector<PointCluster> out;
  for (auto& s : sums) {
    const double mx = s.x / s.n, my = s.y / s.n;
    if (!keep(s.n, mx, my)) continue;
    s.slot = static_cast<int>(out.size());
    out.emplace_back();
    out.back().points.reserve(s.n);
    out.back().mean_x = mx;
    out.back().mean_y = my;
  }
  for (const Piece& piece : labels.pieces) {
    const int slot = sums[piece.cluster].slot;
    if (slot < 0) continue;
    auto& dst = out[slot].points;
    dst.insert(dst.end(), points.begin() + piece.begin, points.begin() + piece.end);
  }
  return out;
}

std::vector<PointCluster> GatherAll(const std::vector<ScanPoint>& points, const Labels& labels) {
  return Gather(points, labels, [](size_t, double, double) { return true; });
}

}  // namespace

std::vector<PointCluster> EuclideanClusters(const std::vector<ScanPoint>& points,
                                            double angle_increment_rad, double distance_m) {
  return GatherAll(points, EuclideanLabels(points, angle_increment_rad, distance_m));
}

std::vector<PointCluster> JumpDistanceClusters(const std::vector<ScanPoint>& points,
                                               double distance_m) {
  return GatherAll(points, JumpDistanceLabels(points, distance_m));
}

std::vector<PointCluster> SegmentScan(const LaserScan& scan, const v1::SegmentationConfig& config) {
  const std::vector<ScanPoint> points = ValidPoints(scan);
  const Labels labels =
      config.method() == v1::SEGMENTATION_METHOD_JUMP_DISTANCE
          ? JumpDistanceLabels(points, config.cluster_distance_m())
          : EuclideanLabels(points, scan.angle_increment_rad, config.cluster_distance_m());
  const double max_d2 = config.max_detection_distance_m() * config.max_detection_distance_m();
  // Labels run in the order of their first beams, so the kept clusters do too.
  return Gather(points, labels, [&](size_t n, double mx, double my) {
    return n >= config.min_points() && n <= config.max_points() && mx * mx + my * my <= max_d2;
  });
}

}  // namespace legd::perception
