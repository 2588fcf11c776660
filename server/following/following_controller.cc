#include "server/following/following_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace legd::following {
namespace {

constexpr double kTargetLegRadiusM = 0.35;
constexpr double kMaxStepS = 0.2;  // a longer gap is not integrated in one step

}  // namespace

const char* LimitReasonName(LimitReason r) {
  switch (r) {
    case LimitReason::kNone: return "none";
    case LimitReason::kNoTarget: return "no_target";
    case LimitReason::kSpeedLimit: return "speed_limit";
    case LimitReason::kAccelLimit: return "accel_limit";
    case LimitReason::kTurnLimit: return "turn_limit";
    case LimitReason::kSlowDown: return "slow_down";
    case LimitReason::kObstacle: return "obstacle";
    case LimitReason::kDisabled: return "disabled";
    case LimitReason::kEmergencyStop: return "emergency_stop";
    case LimitReason::kDriverFault: return "driver_fault";
    case LimitReason::kStaleScan: return "stale_scan";
    case LimitReason::kShutdown: return "shutdown";
  }
  return "?";
}

VelocitySetpoint FollowingController::Make(absl::Time t, LimitReason reason) const {
  VelocitySetpoint s;
  s.time = t;
  s.linear_mps = v_;
  s.angular_radps = w_;
  s.left_wheel_mps = v_ - w_ * cfg_.track_width_m() / 2;
  s.right_wheel_mps = v_ + w_ * cfg_.track_width_m() / 2;
  s.limit_reason = reason;
  return s;
}

VelocitySetpoint FollowingController::Stop(absl::Time t, LimitReason reason) {
  v_ = w_ = 0;
  last_ = t;
  return Make(t, reason);
}

double FollowingController::FreeDistanceAhead(const perception::LaserScan& scan,
                                              const std::optional<FollowTarget>& target) const {
  const double half = cfg_.footprint_half_width_m() + cfg_.stop_margin_m();
  double free = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const float r = scan.ranges_m[i];
    if (!std::isfinite(r) || r < scan.range_min_m) continue;
    const double a = scan.angle_min_rad + i * scan.angle_increment_rad;
    const double x = r * std::cos(a), y = r * std::sin(a);
    if (x <= 0 || std::abs(y) > half) continue;
    if (target && std::hypot(x - target->x_m, y - target->y_m) < kTargetLegRadiusM) continue;
    free = std::min(free, x - cfg_.footprint_front_m());
  }
  return free;
}

VelocitySetpoint FollowingController::Update(absl::Time t, const std::optional<FollowTarget>& target,
                                             const perception::LaserScan& scan) {
  const double dt = last_ ? std::clamp(absl::ToDoubleSeconds(t - *last_), 0.0, kMaxStepS) : 0.0;
  last_ = t;
  LimitReason reason = LimitReason::kNone;
  double v_want, w_want;
  if (target) {
    // Eq. 9 as a spring-damper: F_k = k (d - L_s) along the bearing; the
    // damper acts on the speed relative to the target's, so the robot
    // settles at L_s behind a walking target instead of lagging.
    const double d = std::hypot(target->x_m, target->y_m);
    const double theta = std::atan2(target->y_m, target->x_m);
    const double force = cfg_.stiffness_npm() * (d - cfg_.safe_distance_m());
    const double a_v = (force * std::cos(theta) - cfg_.damping_nspm() * (v_ - target->forward_speed_mps)) /
                       cfg_.mass_kg();
    const double a_w = (cfg_.turn_stiffness_nm() * std::sin(theta) - cfg_.turn_damping_nms() * w_) / cfg_.inertia_kgm2();
    v_want = v_ + a_v * dt;
    w_want = w_ + a_w * dt;
  } else {
    reason = LimitReason::kNoTarget;
    v_want = 0;
    w_want = 0;
  }
  // Acceleration limits (also bound the no-target ramp-down).
  const double dv_max = cfg_.max_linear_accel_mps2() * dt;
  const double dw_max = cfg_.max_angular_accel_radps2() * dt;
  double v = std::clamp(v_want, v_ - dv_max, v_ + dv_max);
  double w = std::clamp(w_want, w_ - dw_max, w_ + dw_max);
  if (reason == LimitReason::kNone && v != v_want) reason = LimitReason::kAccelLimit;
  if (reason == LimitReason::kNone && w != w_want) reason = LimitReason::kTurnLimit;
  // Speed and turn-rate limits.
  const double v_lim = std::clamp(v, -cfg_.max_reverse_mps(), cfg_.max_linear_mps());
  if (v_lim != v && reason != LimitReason::kNoTarget) reason = LimitReason::kSpeedLimit;
  v = v_lim;
  const double w_lim = std::clamp(w, -cfg_.max_angular_radps(), cfg_.max_angular_radps());
  if (w_lim != w && reason != LimitReason::kNoTarget) reason = LimitReason::kTurnLimit;
  w = w_lim;
  // Stop zone: forward motion only as far as the corridor ahead is free.
  if (v > 0) {
    const double free = FreeDistanceAhead(scan, target);
    if (free <= cfg_.stop_margin_m()) {
      v = 0;
      reason = LimitReason::kObstacle;
    } else if (free < cfg_.stop_margin_m() + cfg_.slow_down_distance_m()) {
      const double cap = cfg_.max_linear_mps() * (free - cfg_.stop_margin_m()) / cfg_.slow_down_distance_m();
      if (v > cap) {
        v = cap;
        reason = LimitReason::kSlowDown;
      }
    }
  }
  v_ = v;
  w_ = w;
  return Make(t, reason);
}

}  // namespace legd::following
