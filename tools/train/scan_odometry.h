#pragma once

#include <memory>
#include <vector>

#include "base/laser_scan.h"
#include "base/rigid2.h"

namespace legd::train {

// How a laser moved, from its scans alone: for recordings without odometry
// (the leg_tracker_benchmarks' outdoor bag), so that what stays put can
// still be told from what walks. Each scan is matched against the latest
// keyframe by point-to-line ICP (Censi's PL-ICP objective, solved by
// Gauss-Newton with Huber weights so that walkers in view do not pull the
// estimate), starting from a constant-velocity guess; a new keyframe is
// taken once the laser has moved or turned enough from the last one, which
// bounds the drift between keyframes to one match's error.
class ScanOdometry {
 public:
  struct Options {
    double max_range_m = 8;            // farther returns are not matched
    int max_points = 720;              // evenly thinned to this many per scan
    double max_pair_distance_m = 0.4;  // the first iterations' gate, halved twice
    double huber_m = 0.05;
    int iterations = 30;
    int min_pairs = 12;             // fewer: the match failed, the guess stands
    double min_inlier_share = 0.3;  // of the scan's points, paired within 0.1 m at the end
    double keyframe_distance_m = 0.3;
    double keyframe_angle_rad = 0.2;
  };

  ScanOdometry();
  explicit ScanOdometry(const Options& options);
  ~ScanOdometry();

  // The sensor's pose, in the first scan's sensor frame, when `scan` was taken.
  Rigid2 Add(const LaserScan& scan);

  int scans() const { return scans_; }
  // Scans after the first that could not be matched (too few points paired,
  // or no keyframe yet to match against): their pose is the guess.
  int failed_matches() const { return failed_; }

 private:
  struct Keyframe;
  struct Point {
    double x = 0, y = 0;
  };
  std::vector<Point> Points(const LaserScan& scan) const;
  void TakeKeyframe(const std::vector<Point>& points, const Rigid2& pose);
  // Refines `pose` (the scan's points to the keyframe's frame, the world);
  // false when too few points pair up.
  bool Match(const std::vector<Point>& points, Rigid2* pose) const;

  Options o_;
  std::unique_ptr<Keyframe> key_;
  Rigid2 key_pose_, last_, before_last_;
  int scans_ = 0, failed_ = 0;
};

}  // namespace legd::train
