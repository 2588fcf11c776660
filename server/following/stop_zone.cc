#include "server/following/stop_zone.h"

#include <algorithm>
#include <cmath>

namespace legd::following {
namespace {

// Holds the speed |v| to `cap` along the same arc (ω scaled with v), or
// stops when nothing is free; forwards and backwards alike.
void LimitToCap(double cap, BaseVelocity* v, LimitReason* reason) {
  if (cap <= 0) {
    v->linear_mps = 0;
    *reason = LimitReason::kObstacle;
  } else if (std::abs(v->linear_mps) > cap) {
    v->angular_radps *= cap / std::abs(v->linear_mps);
    v->linear_mps = std::copysign(cap, v->linear_mps);
    *reason = LimitReason::kSlowDown;
  }
}

}  // namespace

StopZone::Config StopZone::Config::From(const v1::FollowingControllerConfig& c) {
  Config z;
  z.max_linear_mps = c.max_linear_mps();
  z.max_reverse_mps = c.max_reverse_mps();
  z.max_angular_radps = c.max_angular_radps();
  z.detour = c.detour();
  z.turn_done_rad = c.detour_planner().turn_done_rad();
  z.turn_gain_per_s = c.detour_planner().turn_gain_per_s();
  return z;
}

void StopZone::BeginStep(double turned_rad, bool has_target) {
  // Judged again after every few degrees, the robot would give the turn up
  // for a crawl towards the post it is turning away from.
  if (turn_left_rad_ == 0) return;
  const double left = turn_left_rad_ - turned_rad;
  const bool over = !has_target || !cfg_.detour || left * turn_left_rad_ <= 0 ||
                    std::abs(left) < cfg_.turn_done_rad;
  turn_left_rad_ = over ? 0 : left;
}

StopZone::Result StopZone::Apply(const BaseVelocity& limited,
                                 const std::optional<FollowTarget>& target, Surroundings& around,
                                 const DetourPlanner& planner) {
  bool turning = false;
  Result r{limited, LimitReason::kNone};
  if (limited.linear_mps > 0) {
    r = Forward(limited, target, around, planner, &turning);
  } else if (limited.linear_mps < 0) {
    r = Backward(limited, around);
  }
  // A turn in place is carried on only while the way forward stays blocked.
  if (!turning) turn_left_rad_ = 0;
  return r;
}

StopZone::Result StopZone::Forward(const BaseVelocity& limited,
                                   const std::optional<FollowTarget>& target, Surroundings& around,
                                   const DetourPlanner& planner, bool* turning) {
  Result r{limited, LimitReason::kNone};
  double& v = r.velocity.linear_mps;
  double& w = r.velocity.angular_radps;
  const double curvature = w / v;
  const double cap =
      around.SpeedCap(around.path().FreeLength(curvature, true), cfg_.max_linear_mps);
  if (cap < v && target && cfg_.detour) {
    // Something in the way: steer around it, on the free arc that brings
    // the robot closest to its place behind the target within the horizon.
    const std::optional<DetourPlanner::Detour> d =
        turn_left_rad_ != 0 ? DetourPlanner::Detour{0, 0, turn_left_rad_}
                            : planner.Choose(around, *target, curvature, v, cap);
    if (d && d->turn_rad != 0) {
      // Turn towards the way out (proportionally, so it does not overshoot).
      v = 0;
      w = std::clamp(cfg_.turn_gain_per_s * d->turn_rad, -cfg_.max_angular_radps,
                     cfg_.max_angular_radps);
      turn_left_rad_ = d->turn_rad;
      *turning = true;
      r.reason = LimitReason::kDetour;
    } else if (d) {
      v = std::min(v, d->speed_mps);  // the acceleration limit still holds
      w = std::clamp(v * d->curvature_per_m, -cfg_.max_angular_radps, cfg_.max_angular_radps);
      // A turn-rate clamp tightens nothing: keep the arc, slow down on it.
      v = std::abs(d->curvature_per_m) > 1e-9 ? std::min(v, std::abs(w / d->curvature_per_m)) : v;
      r.reason = LimitReason::kDetour;
    }
  }
  // The target's own legs do not slow the robot (it follows at L_s), but
  // it never drives into them either.
  const bool touches_target =
      target && v > 0 && around.PathThroughTarget().FreeLength(w / v, true) <= 0;
  if (touches_target) {
    v = 0;
    r.reason = LimitReason::kObstacle;
  } else if (r.reason != LimitReason::kDetour) {
    LimitToCap(cap, &r.velocity, &r.reason);
  }
  return r;
}

StopZone::Result StopZone::Backward(const BaseVelocity& limited, Surroundings& around) const {
  // Backing off from a target that came too close: only into space the
  // scan saw free behind.
  Result r{limited, LimitReason::kNone};
  const double cap = around.path().sees_behind()
                         ? around.SpeedCap(around.path().FreeLength(
                                               limited.angular_radps / limited.linear_mps, false),
                                           cfg_.max_reverse_mps)
                         : 0;
  LimitToCap(cap, &r.velocity, &r.reason);
  return r;
}

}  // namespace legd::following
