#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "base/laser_scan.h"
#include "base/rigid2.h"

namespace legd::following {

// One LiDAR's latest scan and where that LiDAR sits on the base: the stop
// zone is built from those of every LiDAR that watches it.
struct MountedScan {
  const LaserScan* scan = nullptr;
  Rigid2 on_base;
};

// The stop zone of FollowingController: the scan points that could block
// the robot, in the robot's base frame (x forward from the base origin),
// and how far the robot's circular footprint can travel along a circular
// arc, forwards or backwards, before it touches one. A circle turns in place
// without sweeping anything new, so only travel is checked. A beam with no
// usable return (NaN, or below the minimum range) is unknown, never free:
// it counts as a point just outside the footprint along that beam, which
// blocks motion towards it. +inf is "no return within range", free. Pure.
class SweptPath {
 public:
  // `clearance_m`: the footprint's radius plus the margin to keep. Points
  // within `ignore_radius_m` of `ignore` (the target's legs, base frame) and
  // beyond `lookahead_m` of the footprint are dropped. `sensor_on_base`: the
  // LiDAR's mounting pose (robot.sensor_*), which takes scan points into the
  // base frame.
  SweptPath(const LaserScan& scan, double clearance_m, double lookahead_m,
            std::optional<std::pair<double, double>> ignore, double ignore_radius_m,
            const Rigid2& sensor_on_base = {})
      : SweptPath({MountedScan{&scan, sensor_on_base}}, clearance_m, lookahead_m, ignore,
                  ignore_radius_m) {}
  // The points of several LiDARs' scans, each at its mounting pose.
  SweptPath(const std::vector<MountedScan>& scans, double clearance_m, double lookahead_m,
            std::optional<std::pair<double, double>> ignore, double ignore_radius_m);

  // Distance the footprint's centre can travel along the arc of signed
  // curvature `curvature_per_m` (positive turns left) before the clearance
  // circle touches a point: forwards (`forward`) or backwards. A point
  // already inside the circle blocks only motion that brings it closer.
  // +inf if nothing is in the way within the lookahead. Backwards, the
  // curvature is that of the path driven in reverse, ω / v.
  // `heading_rad`: as if the robot had first turned in place by this much.
  double FreeLength(double curvature_per_m, bool forward, double heading_rad = 0) const;

  // Whether a scan saw behind the robot at all (a LiDAR with less than a
  // full circle may not): reversing blind is not allowed.
  bool sees_behind() const { return sees_behind_; }

 private:
  void AddScan(const LaserScan& scan, const Rigid2& sensor_on_base, double lookahead_m,
               const std::optional<std::pair<double, double>>& ignore, double ignore_radius_m);

  struct Point {
    double x, y;
    double norm;  // distance from the base origin
  };
  double clearance_m_;
  std::vector<Point> points_;  // nearest first
  bool sees_behind_ = false;
};

}  // namespace legd::following
