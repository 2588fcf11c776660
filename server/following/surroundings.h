#pragma once

#include <optional>
#include <vector>

#include "legd/v1/following.pb.h"
#include "server/following/follow_target.h"
#include "server/following/navigation_field.h"
#include "server/following/swept_path.h"

namespace legd::following {

// What one following step sees round the robot, from the latest scans of
// every LiDAR that watches the stop zone: the swept path (how far the
// footprint can travel along an arc) and the navigation field (the path
// distance round the obstacles to the target's place). Each is built on
// first use and once per step, shared by the detour planner and the stop
// zone. A seen target's legs are left out of both; an unseen target's
// place counts like any other point.
class Surroundings {
 public:
  struct Config {
    double clearance_m = 0.45;          // footprint radius + stop margin
    double slow_down_distance_m = 0.8;  // the speed cap's ramp (SpeedCap)
    double lookahead_m = 2.3;           // points beyond this are dropped
    double goal_radius_m = 1.0;         // the navigation field's goal: within L_s of the target
    double grid_resolution_m = 0.1;     // of the navigation field
    static Config From(const v1::FollowingControllerConfig& c);
  };
  // The radius round a seen target's position whose points are its legs.
  static constexpr double kTargetLegRadiusM = 0.35;

  // `scans` must outlive this.
  Surroundings(const std::vector<MountedScan>& scans, const std::optional<FollowTarget>& target,
               const Config& config)
      : scans_(scans), target_(target), cfg_(config) {}
  Surroundings(std::vector<MountedScan>&&, const std::optional<FollowTarget>&,
               const Config&) = delete;  // would hold a dangling reference

  const SweptPath& path();
  // Only with a target.
  const NavigationField& field();
  // The swept path counting the target's legs too: the robot never drives
  // into them. Built on each call.
  SweptPath PathThroughTarget() const;

  // The speed allowed with `free_m` of free path (SweptPath::FreeLength):
  // zero at none, rising linearly over the slow-down distance to `max_mps`.
  double SpeedCap(double free_m, double max_mps) const;

 private:
  SweptPath BuildPath(bool leave_out_legs) const;

  const std::vector<MountedScan>& scans_;
  const std::optional<FollowTarget> target_;
  const Config cfg_;
  std::optional<SweptPath> path_;
  std::optional<NavigationField> field_;
};

}  // namespace legd::following
