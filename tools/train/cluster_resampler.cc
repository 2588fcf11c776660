#include "tools/train/cluster_resampler.h"

#include <cmath>
#include <limits>
#include <vector>

#include "server/perception/scan_segmenter.h"

namespace legd::train {
namespace {

struct Xy {
  double x = 0, y = 0;
};

double Cross(Xy a, Xy b) { return a.x * b.y - a.y * b.x; }

// Distance along the unit ray d from the origin to its nearest crossing of
// the polyline, or nothing.
std::optional<double> NearestCrossing(const std::vector<Xy>& line, Xy d) {
  std::optional<double> best;
  for (size_t i = 0; i + 1 < line.size(); ++i) {
    const Xy a = line[i], e{line[i + 1].x - a.x, line[i + 1].y - a.y};
    const double denom = Cross(d, e);
    if (std::abs(denom) < 1e-15) continue;  // parallel to the beam
    const double t = Cross(a, d) / denom;   // along the segment
    const double s = Cross(a, e) / denom;   // along the beam
    if (t < 0 || t > 1 || s <= 0) continue;
    if (!best || s < *best) best = s;
  }
  return best;
}

}  // namespace

std::optional<ResampledCluster> ResampleCluster(const perception::PointCluster& cluster,
                                                bool free_before, bool free_after,
                                                const Viewpoint& view,
                                                const v1::SegmentationConfig& segmentation,
                                                std::mt19937_64* rng) {
  const auto& p = cluster.points;
  if (p.size() < 2 || !(view.angle_increment_rad > 0) || !(view.range_m > 0) ||
      !(view.range_noise_m >= 0)) {
    return std::nullopt;
  }
  const double mx = cluster.mean_x, my = cluster.mean_y;
  const double r0 = std::hypot(mx, my);
  if (!(r0 > 0)) return std::nullopt;
  // Turn the mean onto the x axis and move it to the new range.
  const double c = mx / r0, s = my / r0, shift = view.range_m - r0;
  std::vector<Xy> line;
  line.reserve(p.size());
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& q : p) {
    const Xy v{c * q.x + s * q.y + shift, -s * q.x + c * q.y};
    if (!(v.x > 0)) return std::nullopt;  // moved onto or behind the laser
    const double a = std::atan2(v.y, v.x);
    lo = std::min(lo, a);
    hi = std::max(hi, a);
    line.push_back(v);
  }
  const double inc = view.angle_increment_rad;
  const long first = static_cast<long>(std::floor(lo / inc - view.phase));
  const long last = static_cast<long>(std::ceil(hi / inc - view.phase));
  if (last - first > 100000) return std::nullopt;

  ResampledCluster out;
  LaserScan& scan = out.scan;
  scan.angle_increment_rad = inc;
  scan.angle_min_rad = (first - 1 + view.phase) * inc;  // one beam before the first that may hit
  scan.range_min_m = 0.01;
  scan.range_max_m = 100;
  scan.ranges_m.assign(static_cast<size_t>(last - first + 3),
                       std::numeric_limits<float>::quiet_NaN());
  // A normal distribution needs a spread above 0; none means exact ranges.
  std::optional<std::normal_distribution<double>> noise;
  if (view.range_noise_m > 0) noise.emplace(0.0, view.range_noise_m);
  int hit_first = -1, hit_last = -1;
  for (size_t i = 1; i + 1 < scan.ranges_m.size(); ++i) {
    const double a = scan.angle_min_rad + static_cast<double>(i) * inc;
    const auto at = NearestCrossing(line, Xy{std::cos(a), std::sin(a)});
    if (!at) continue;
    const double r = noise ? *at + (*noise)(*rng) : *at;
    if (!scan.IsValidRange(static_cast<float>(r))) continue;
    scan.ranges_m[i] = static_cast<float>(r);
    if (hit_first < 0) hit_first = static_cast<int>(i);
    hit_last = static_cast<int>(i);
  }
  if (hit_first < 0) return std::nullopt;
  // The neighbours as the original had them: farther and valid, or nothing.
  if (free_before) scan.ranges_m[hit_first - 1] = scan.ranges_m[hit_first] + 1.0f;
  if (free_after) scan.ranges_m[hit_last + 1] = scan.ranges_m[hit_last] + 1.0f;

  auto clusters = perception::SegmentScan(scan, segmentation);
  // The far neighbours are a cluster of one point each when kept; what
  // matters is that the object is one.
  std::optional<perception::PointCluster> object;
  for (auto& k : clusters) {
    if (k.first_beam() > hit_last || k.last_beam() < hit_first) continue;
    if (object) return std::nullopt;  // split in two
    object = std::move(k);
  }
  if (!object || object->points.size() < 2) return std::nullopt;
  out.cluster = std::move(*object);
  return out;
}

}  // namespace legd::train
