#include "server/following/surroundings.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace legd::following {

Surroundings::Config Surroundings::Config::From(const v1::FollowingControllerConfig& c) {
  Config s;
  s.clearance_m = c.footprint_radius_m() + c.stop_margin_m();
  s.slow_down_distance_m = c.slow_down_distance_m();
  // As far as the detour planner looks: the slow-down ramp, and a horizon
  // at full speed beyond it.
  s.lookahead_m = c.slow_down_distance_m() + c.detour_planner().horizon_s() * c.max_linear_mps();
  s.goal_radius_m = c.safe_distance_m();
  s.grid_resolution_m = c.detour_planner().grid_resolution_m();
  return s;
}

SweptPath Surroundings::BuildPath(bool leave_out_legs) const {
  std::optional<std::pair<double, double>> legs;
  if (leave_out_legs && target_ && target_->seen) legs = std::make_pair(target_->x_m, target_->y_m);
  return SweptPath(scans_, cfg_.clearance_m, cfg_.lookahead_m, legs, kTargetLegRadiusM);
}

const SweptPath& Surroundings::path() {
  if (!path_) path_.emplace(BuildPath(true));
  return *path_;
}

SweptPath Surroundings::PathThroughTarget() const { return BuildPath(false); }

const NavigationField& Surroundings::field() {
  if (field_) return *field_;
  const FollowTarget& target = *target_;
  std::vector<std::pair<double, double>> obstacles;
  const double leg2 = kTargetLegRadiusM * kTargetLegRadiusM;
  for (const MountedScan& mounted : scans_) {
    // Onto the base (Rigid2::Apply with its sine and cosine taken once: this
    // runs over every point of the scan).
    const Rigid2& m = mounted.on_base;
    const double c = std::cos(m.yaw), s = std::sin(m.yaw);
    for (const auto& p : ValidPoints(*mounted.scan)) {
      const double x = m.x + c * p.x - s * p.y, y = m.y + s * p.x + c * p.y;
      const double dx = x - target.x_m, dy = y - target.y_m;
      if (!target.seen || dx * dx + dy * dy > leg2) obstacles.emplace_back(x, y);
    }
  }
  NavigationField::Options nav;
  nav.resolution_m = cfg_.grid_resolution_m;
  nav.clearance_m = cfg_.clearance_m;
  nav.goal_radius_m = cfg_.goal_radius_m;
  field_.emplace(obstacles, target.x_m, target.y_m, nav);
  return *field_;
}

double Surroundings::SpeedCap(double free_m, double max_mps) const {
  if (free_m <= 0) return 0;
  if (cfg_.slow_down_distance_m <= 0) return max_mps;
  return std::min(max_mps, max_mps * free_m / cfg_.slow_down_distance_m);
}

}  // namespace legd::following
