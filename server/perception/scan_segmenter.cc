#include "server/perception/scan_segmenter.h"

#include <algorithm>
#include <cmath>
#include <limits>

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

double Dist2(const ScanPoint& a, const ScanPoint& b) {
  const double dx = a.x - b.x, dy = a.y - b.y;
  return dx * dx + dy * dy;
}

// How many beams ahead a point within `distance_m` of a point at `range` can
// be: asin(d / r) / increment, everything when d >= r (the sensor is inside
// the neighbourhood).
int BeamWindow(double range, double distance_m, double angle_increment_rad) {
  if (distance_m >= range || angle_increment_rad <= 0) return std::numeric_limits<int>::max();
  const double beams = std::asin(distance_m / range) / std::abs(angle_increment_rad);
  return beams >= std::numeric_limits<int>::max() ? std::numeric_limits<int>::max()
                                                  : static_cast<int>(beams);
}

}  // namespace

std::vector<PointCluster> EuclideanClusters(const std::vector<ScanPoint>& points,
                                            double angle_increment_rad, double distance_m) {
  // Region growing exactly as leg_tracker's ScanProcessor::splitConnected: the
  // unassigned points form a beam-ordered list; a cluster starts at the first
  // of them and grows breadth-first, each member q claiming every unassigned
  // point with beam < q.beam + window(q.range) that lies strictly within
  // distance_m. The list is kept as next-pointers so claiming is O(1).
  const int n = static_cast<int>(points.size());
  const double d2 = distance_m * distance_m;
  std::vector<int> next(n + 1);  // next[n] is the head sentinel
  for (int i = 0; i < n; ++i) next[i] = i + 1;
  next[n] = 0;
  auto head = [&]() -> int& { return next[n]; };
  std::vector<PointCluster> clusters;
  std::vector<int> queue;
  while (head() < n) {
    queue.clear();
    queue.push_back(head());
    head() = next[head()];
    for (size_t qi = 0; qi < queue.size(); ++qi) {
      const ScanPoint& q = points[queue[qi]];
      const int window = BeamWindow(q.range, distance_m, angle_increment_rad);
      const long limit = static_cast<long>(q.beam) + window;
      int prev = n;  // predecessor in the list (sentinel = head)
      for (int cur = head(); cur < n && points[cur].beam < limit; cur = next[prev]) {
        if (Dist2(q, points[cur]) < d2) {
          queue.push_back(cur);
          next[prev] = next[cur];  // unlink
        } else {
          prev = cur;
        }
      }
    }
    std::sort(queue.begin(), queue.end());
    PointCluster c;
    c.points.reserve(queue.size());
    for (int i : queue) c.points.push_back(points[i]);
    UpdateMean(&c);
    clusters.push_back(std::move(c));
  }
  return clusters;
}

std::vector<PointCluster> JumpDistanceClusters(const std::vector<ScanPoint>& points,
                                               double distance_m) {
  std::vector<PointCluster> clusters;
  const double d2 = distance_m * distance_m;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i == 0 || Dist2(points[i - 1], points[i]) > d2) clusters.emplace_back();
    clusters.back().points.push_back(points[i]);
  }
  for (auto& c : clusters) UpdateMean(&c);
  return clusters;
}

std::vector<PointCluster> SegmentScan(const LaserScan& scan,
                                      const v1::SegmentationConfig& config) {
  const std::vector<ScanPoint> points = ValidPoints(scan);
  std::vector<PointCluster> all =
      config.method() == v1::SEGMENTATION_METHOD_JUMP_DISTANCE
          ? JumpDistanceClusters(points, config.cluster_distance_m())
          : EuclideanClusters(points, scan.angle_increment_rad, config.cluster_distance_m());
  std::vector<PointCluster> kept;
  kept.reserve(all.size());
  const double max_d2 = config.max_detection_distance_m() * config.max_detection_distance_m();
  for (auto& c : all) {
    const size_t n = c.points.size();
    if (n < config.min_points() || n > config.max_points()) continue;
    if (c.mean_x * c.mean_x + c.mean_y * c.mean_y > max_d2) continue;
    kept.push_back(std::move(c));
  }
  std::sort(kept.begin(), kept.end(), [](const PointCluster& a, const PointCluster& b) {
    return a.first_beam() < b.first_beam();
  });
  return kept;
}

}  // namespace legd::perception
