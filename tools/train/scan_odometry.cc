#include "tools/train/scan_odometry.h"

#include <cmath>

#include "Eigen/Dense"
#include "nanoflann.hpp"

namespace legd::train {
namespace {

double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

// The keyframe's points in the world frame with their line normals, and a
// k-d tree over them.
struct ScanOdometry::Keyframe {
  std::vector<Point> points;
  std::vector<Point> normals;
  size_t kdtree_get_point_count() const { return points.size(); }
  double kdtree_get_pt(size_t i, size_t dim) const { return dim == 0 ? points[i].x : points[i].y; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const {
    return false;
  }
  using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Keyframe>,
                                                   Keyframe, 2>;
  std::unique_ptr<Tree> tree;
};

ScanOdometry::ScanOdometry() : ScanOdometry(Options{}) {}
ScanOdometry::ScanOdometry(const Options& options) : o_(options) {}
ScanOdometry::~ScanOdometry() = default;

std::vector<ScanOdometry::Point> ScanOdometry::Points(const LaserScan& scan) const {
  std::vector<Point> all;
  ForEachBeamDirection(scan, [&](size_t i, double c, double s) {
    const float r = scan.ranges_m[i];
    if (scan.IsValidRange(r) && r <= o_.max_range_m) all.push_back({r * c, r * s});
  });
  if (static_cast<int>(all.size()) <= o_.max_points) return all;
  std::vector<Point> thinned;
  const double step = static_cast<double>(all.size()) / o_.max_points;
  for (int k = 0; k < o_.max_points; ++k) thinned.push_back(all[static_cast<size_t>(k * step)]);
  return thinned;
}

void ScanOdometry::TakeKeyframe(const std::vector<Point>& points, const Rigid2& pose) {
  auto key = std::make_unique<Keyframe>();
  // A point's normal is across the line through its beam neighbours; points
  // without two near neighbours (edges, lone returns) are not matched onto.
  constexpr double kNeighbourM = 0.3;
  for (size_t i = 1; i + 1 < points.size(); ++i) {
    const Point& a = points[i - 1];
    const Point& b = points[i + 1];
    const double dx = b.x - a.x, dy = b.y - a.y, len = std::hypot(dx, dy);
    if (len == 0 || len > 2 * kNeighbourM ||
        std::hypot(points[i].x - a.x, points[i].y - a.y) > kNeighbourM) {
      continue;
    }
    Point w, n;
    pose.Apply(points[i].x, points[i].y, &w.x, &w.y);
    pose.Rotate(-dy / len, dx / len, &n.x, &n.y);
    key->points.push_back(w);
    key->normals.push_back(n);
  }
  if (key->points.size() < static_cast<size_t>(o_.min_pairs)) return;  // keep the old one
  key->tree =
      std::make_unique<Keyframe::Tree>(2, *key, nanoflann::KDTreeSingleIndexAdaptorParams(10));
  key_ = std::move(key);
  key_pose_ = pose;
}

bool ScanOdometry::Match(const std::vector<Point>& points, Rigid2* pose) const {
  double gate = o_.max_pair_distance_m;
  int inliers = 0;
  for (int it = 0; it < o_.iterations; ++it) {
    if (it == o_.iterations / 3 || it == 2 * o_.iterations / 3) gate /= 2;
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    int pairs = 0;
    inliers = 0;
    for (const Point& p : points) {
      double w[2];
      pose->Apply(p.x, p.y, &w[0], &w[1]);
      uint32_t idx = 0;
      double d2 = 0;
      if (key_->tree->knnSearch(w, 1, &idx, &d2) == 0 || d2 > gate * gate) continue;
      const Point& q = key_->points[idx];
      const Point& n = key_->normals[idx];
      const double r = n.x * (w[0] - q.x) + n.y * (w[1] - q.y);
      // d(residual)/d(x, y, yaw) for a small turn about the sensor.
      const Eigen::Vector3d J(n.x, n.y, n.x * -(w[1] - pose->y) + n.y * (w[0] - pose->x));
      const double weight = std::abs(r) <= o_.huber_m ? 1.0 : o_.huber_m / std::abs(r);
      H += weight * J * J.transpose();
      g += weight * J * r;
      ++pairs;
      inliers += std::sqrt(d2) <= 0.1;
    }
    if (pairs < o_.min_pairs) return false;
    // A little damping: along a corridor or a single wall the match cannot
    // tell how far the laser went, and the step then stays small there
    // instead of running off.
    H += 1e-3 * pairs * Eigen::Matrix3d::Identity();
    const Eigen::Vector3d step = -H.ldlt().solve(g);
    if (!step.allFinite()) return false;
    pose->x += step.x();
    pose->y += step.y();
    pose->yaw = WrapAngle(pose->yaw + step.z());
    if (step.head<2>().norm() < 1e-5 && std::abs(step.z()) < 1e-6 &&
        gate <= o_.max_pair_distance_m / 4)
      break;
  }
  return inliers >= o_.min_inlier_share * static_cast<double>(points.size());
}

Rigid2 ScanOdometry::Add(const LaserScan& scan) {
  const auto points = Points(scan);
  ++scans_;
  if (!key_) {
    // The first scan (or every scan until one has enough structure) is the
    // origin; after the first, a scan with nothing to match is a failed
    // match, so a recording never placed does not pass for a placed one.
    failed_ += scans_ > 1;
    TakeKeyframe(points, last_);
    before_last_ = last_;
    return last_;
  }
  // Constant velocity: the last step again.
  const Rigid2 step = before_last_.Inverse() * last_;
  Rigid2 guess = last_ * step;
  Rigid2 pose = guess;
  if (!Match(points, &pose)) {
    ++failed_;
    pose = guess;
  }
  before_last_ = last_;
  last_ = pose;
  const Rigid2 from_key = key_pose_.Inverse() * pose;
  if (std::hypot(from_key.x, from_key.y) >= o_.keyframe_distance_m ||
      std::abs(WrapAngle(from_key.yaw)) >= o_.keyframe_angle_rad) {
    TakeKeyframe(points, pose);
  }
  return pose;
}

}  // namespace legd::train
