#include "server/following/following_controller.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <utility>
#include <vector>

#include "server/following/navigation_field.h"

namespace legd::following {
namespace {

constexpr double kTargetLegRadiusM = 0.35;
constexpr double kMaxStepS = 0.2;  // a longer gap is not integrated in one step
// Detours: arcs of these curvatures (1/m, radius down to 0.5 m) are tried,
// each judged by where it takes the robot within the horizon.
constexpr int kDetourArcs = 33;
constexpr double kMaxDetourCurvaturePerM = 2.0;
constexpr int kDetourHeadings = 24;  // turns in place, every 15°
constexpr double kDetourHorizonS = 1.0;
// Below this speed on the best arc, turning in place towards a way out is
// better than creeping.
constexpr double kMinDetourSpeedMps = 0.15;
constexpr double kMinTurnGainM = 0.05;
constexpr double kTurnDoneRad = 0.05;  // a turn in place this close to its heading is done
// A detour is taken only if it is this much faster than slowing down on
// the model's own arc, and brings the robot nearer its place.
constexpr double kDetourGainMps = 0.05;
// Ranks a move with no known free path to the target after every one
// that has one.
constexpr double kUnreachableM = 100;
constexpr double kNavigationResolutionM = 0.1;
// With the way to the target blocked, the model aims at the point this far
// out that is nearest along the navigation field, out of these headings,
// if that is this much nearer than straight on.
constexpr double kCarrotM = 0.6;
constexpr int kCarrotHeadings = 48;
constexpr double kCarrotGainM = 0.05;

// Holds the speed |v| to `cap` along the same arc (ω scaled with v), or
// stops when nothing is free; forwards and backwards alike.
void LimitToCap(double cap, double* v, double* w, LimitReason* reason) {
  if (cap <= 0) {
    *v = 0;
    *reason = LimitReason::kObstacle;
  } else if (std::abs(*v) > cap) {
    *w *= cap / std::abs(*v);
    *v = std::copysign(cap, *v);
    *reason = LimitReason::kSlowDown;
  }
}

}  // namespace

const char* LimitReasonName(LimitReason r) {
  switch (r) {
    case LimitReason::kNone:
      return "none";
    case LimitReason::kNoTarget:
      return "no_target";
    case LimitReason::kSpeedLimit:
      return "speed_limit";
    case LimitReason::kAccelLimit:
      return "accel_limit";
    case LimitReason::kTurnLimit:
      return "turn_limit";
    case LimitReason::kSlowDown:
      return "slow_down";
    case LimitReason::kObstacle:
      return "obstacle";
    case LimitReason::kDetour:
      return "detour";
    case LimitReason::kDisabled:
      return "disabled";
    case LimitReason::kEmergencyStop:
      return "emergency_stop";
    case LimitReason::kDriverFault:
      return "driver_fault";
    case LimitReason::kStaleScan:
      return "stale_scan";
    case LimitReason::kShutdown:
      return "shutdown";
    case LimitReason::kInvalidSetpoint:
      return "invalid_setpoint";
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
  turn_left_rad_ = 0;
  last_ = t;
  return Make(t, reason);
}

SweptPath FollowingController::Path(const std::vector<MountedScan>& scans,
                                    const std::optional<FollowTarget>& target) const {
  std::optional<std::pair<double, double>> legs;
  if (target && target->seen) legs = std::make_pair(target->x_m, target->y_m);
  return SweptPath(scans, cfg_.footprint_radius_m() + cfg_.stop_margin_m(),
                   cfg_.slow_down_distance_m() + kDetourHorizonS * cfg_.max_linear_mps(), legs,
                   kTargetLegRadiusM);
}

double FollowingController::FreeDistanceAhead(const LaserScan& scan,
                                              const std::optional<FollowTarget>& target) const {
  return Path({MountedScan{&scan, sensor_on_base_}}, target).FreeLength(0, true);
}

double FollowingController::SpeedCap(double free_m, double max_mps) const {
  if (free_m <= 0) return 0;
  if (cfg_.slow_down_distance_m() <= 0) return max_mps;
  return std::min(max_mps, max_mps * free_m / cfg_.slow_down_distance_m());
}

NavigationField FollowingController::Field(const std::vector<MountedScan>& scans,
                                           const FollowTarget& target) const {
  std::vector<std::pair<double, double>> obstacles;
  const double leg2 = kTargetLegRadiusM * kTargetLegRadiusM;
  for (const MountedScan& mounted : scans) {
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
  nav.resolution_m = kNavigationResolutionM;
  nav.clearance_m = cfg_.footprint_radius_m() + cfg_.stop_margin_m();
  nav.goal_radius_m = cfg_.safe_distance_m();
  return NavigationField(obstacles, target.x_m, target.y_m, nav);
}

double FollowingController::Bearing(const FollowTarget& target,
                                    const std::function<const SweptPath&()>& path,
                                    const std::function<const NavigationField&()>& field) const {
  const double d = std::hypot(target.x_m, target.y_m);
  const double theta = std::atan2(target.y_m, target.x_m);
  const double gap = d - cfg_.safe_distance_m();
  if (!cfg_.detour() || gap <= kCarrotM) return theta;
  if (path().FreeLength(0, true, theta) >= gap) return theta;
  // Something stands between the robot and its place: aim along the
  // shortest way round it instead, so that the model and the detours do
  // not take turns (the model turning back towards the post a detour has
  // just turned away from).
  const NavigationField& nav = field();
  double best =
      nav.DistanceM(kCarrotM * std::cos(theta), kCarrotM * std::sin(theta)) - kCarrotGainM;
  double heading = theta;
  for (int i = 0; i < kCarrotHeadings; ++i) {
    const double h = -M_PI + 2 * M_PI * i / kCarrotHeadings;
    const double n = nav.DistanceM(kCarrotM * std::cos(h), kCarrotM * std::sin(h));
    if (n < best) {
      best = n;
      heading = h;
    }
  }
  return heading;
}

std::optional<FollowingController::Detour> FollowingController::ChooseDetour(
    const SweptPath& path, const NavigationField& field, const FollowTarget& target,
    double model_curvature_per_m, double v_mps, double cap_mps) const {
  // Where the robot should be: on the line to the target, L_s short of it.
  const double d = std::hypot(target.x_m, target.y_m);
  const double k = d > 1e-9 ? std::max(0.0, d - cfg_.safe_distance_m()) / d : 0.0;
  const double gx = target.x_m * k, gy = target.y_m * k;
  // Progress is the path distance round obstacles to within L_s of the
  // target still to go after the horizon; where no free path is known, the
  // straight distance to the place, ranked after every move that has one.
  const auto remaining = [&](double x, double y) {
    const double n = field.DistanceM(x, y);
    return std::isfinite(n) ? n : kUnreachableM + std::hypot(gx - x, gy - y);
  };
  // An arc at the speed the robot has now, as far as it is free; the
  // model's own arc is the one to beat.
  const auto arc = [&](double c, Detour* out) {
    const double free = path.FreeLength(c, true);
    const double speed = std::min(v_mps, SpeedCap(free, cfg_.max_linear_mps()));
    // Travel within the horizon, never past the free length.
    const double s = std::min(speed * kDetourHorizonS, free);
    double ex = s, ey = 0;
    if (std::abs(c) > 1e-9) {
      ex = std::sin(c * s) / c;
      ey = (1 - std::cos(c * s)) / c;
    }
    *out = {speed, c, 0};
    // Among equals, the gentlest change of the model's arc.
    return remaining(ex, ey) + 0.02 * std::abs(c - model_curvature_per_m);
  };
  Detour keep;
  const double keep_cost = arc(model_curvature_per_m, &keep);
  Detour best = keep;
  double best_cost = keep_cost;
  for (int i = 0; i < kDetourArcs; ++i) {
    Detour candidate;
    const double cost = arc(
        -kMaxDetourCurvaturePerM + 2 * kMaxDetourCurvaturePerM * i / (kDetourArcs - 1), &candidate);
    if (candidate.speed_mps > 0 && cost < best_cost) {
      best_cost = cost;
      best = candidate;
    }
  }
  // Only for a real gain: the robot would weave for nothing.
  const auto worth_it = [&]() -> std::optional<Detour> {
    if (best.speed_mps > cap_mps + kDetourGainMps) return best;
    return std::nullopt;
  };
  if (best.speed_mps >= std::min(kMinDetourSpeedMps, v_mps)) return worth_it();
  // Every arc forward is (nearly) blocked: turn in place towards the best
  // way out first, then straight (a circle turns freely) — if that gets the
  // robot at least kMinTurnGainM nearer its place than creeping or waiting.
  best_cost = std::min(best_cost, remaining(0, 0)) - kMinTurnGainM;
  std::optional<Detour> turn;
  for (int i = 1; i < kDetourHeadings; ++i) {
    const double heading = -M_PI + 2 * M_PI * i / kDetourHeadings;
    if (std::abs(heading) < 1e-9) continue;
    const double free = path.FreeLength(0, true, heading);
    // Judged at the speed it would allow, not at the creep the robot is at,
    // and by a whole horizon's drive after the turn: counting the turn's
    // time against the horizon, no turn past 90° (over 1 s at 1.5 rad/s)
    // could ever win, and a robot whose way round a post lay on the post's
    // far side crept at it for seconds (docs/following.md, 2026-12-18).
    const double speed = SpeedCap(free, cfg_.max_linear_mps());
    const double s = std::min(speed * kDetourHorizonS, free);
    // The nearest the way along the heading comes to the target's place:
    // the robot turns again on the way, so a long drive past the best
    // point (say, sideways past the post) is no worse than stopping there.
    double cost = remaining(s * std::cos(heading), s * std::sin(heading));
    for (double r = kNavigationResolutionM; r < s; r += kNavigationResolutionM) {
      cost = std::min(cost, remaining(r * std::cos(heading), r * std::sin(heading)));
    }
    cost += 0.02 * std::abs(heading);
    if (cost < best_cost) {
      best_cost = cost;
      turn = Detour{0, 0, heading};
    }
  }
  return turn ? turn : worth_it();
}

VelocitySetpoint FollowingController::Update(absl::Time t,
                                             const std::optional<FollowTarget>& target,
                                             const std::vector<MountedScan>& scans) {
  const double dt = last_ ? std::clamp(absl::ToDoubleSeconds(t - *last_), 0.0, kMaxStepS) : 0.0;
  last_ = t;
  // A turn in place chosen as a detour is carried on while the way forward
  // stays blocked: judged again after every few degrees, the robot would
  // give the turn up for a crawl towards the post it is turning away from.
  const double turned = w_ * dt;
  if (turn_left_rad_ != 0) {
    const double left = turn_left_rad_ - turned;
    turn_left_rad_ =
        (!target || !cfg_.detour() || left * turn_left_rad_ <= 0 || std::abs(left) < kTurnDoneRad)
            ? 0
            : left;
  }
  // Built at most once per step, and only when needed.
  std::optional<SweptPath> path_cache;
  std::optional<NavigationField> field_cache;
  const std::function<const SweptPath&()> path = [&]() -> const SweptPath& {
    if (!path_cache) path_cache.emplace(Path(scans, target));
    return *path_cache;
  };
  const std::function<const NavigationField&()> field = [&]() -> const NavigationField& {
    if (!field_cache) field_cache.emplace(Field(scans, *target));
    return *field_cache;
  };
  LimitReason reason = LimitReason::kNone;
  double v_want, w_want;
  if (target) {
    // Eq. 9 as a spring-damper: F_k = k (d - L_s) along the bearing; the
    // damper acts on the speed relative to the target's, so the robot
    // settles at L_s behind a walking target instead of lagging.
    const double d = std::hypot(target->x_m, target->y_m);
    const double theta = Bearing(*target, path, field);
    const double force = cfg_.stiffness_npm() * (d - cfg_.safe_distance_m());
    const double a_v =
        (force * std::cos(theta) - cfg_.damping_nspm() * (v_ - target->forward_speed_mps)) /
        cfg_.mass_kg();
    const double a_w = (cfg_.turn_stiffness_nm() * std::sin(theta) - cfg_.turn_damping_nms() * w_) /
                       cfg_.inertia_kgm2();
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
  // A target's own cap (an unseen one's) holds both ways.
  // NaN fails closed.
  const double cap_mps = !target                       ? cfg_.max_linear_mps()
                         : target->max_linear_mps >= 0 ? target->max_linear_mps
                                                       : 0.0;
  const double v_lim = std::clamp(v, -std::min(cfg_.max_reverse_mps(), cap_mps),
                                  std::min(cfg_.max_linear_mps(), cap_mps));
  if (v_lim != v && reason != LimitReason::kNoTarget) reason = LimitReason::kSpeedLimit;
  v = v_lim;
  const double w_lim = std::clamp(w, -cfg_.max_angular_radps(), cfg_.max_angular_radps());
  if (w_lim != w && reason != LimitReason::kNoTarget) reason = LimitReason::kTurnLimit;
  w = w_lim;
  // Stop zone: motion only as far as the band the footprint sweeps is free.
  bool turning = false;
  if (v > 0) {
    const double curvature = w / v;
    const double cap = SpeedCap(path().FreeLength(curvature, true), cfg_.max_linear_mps());
    if (cap < v && target && cfg_.detour()) {
      // Something in the way: steer around it, on the free arc that brings
      // the robot closest to its place behind the target within the horizon.
      const std::optional<Detour> d =
          turn_left_rad_ != 0 ? Detour{0, 0, turn_left_rad_}
                              : ChooseDetour(path(), field(), *target, curvature, v, cap);
      if (d && d->turn_rad != 0) {
        // Turn towards the way out (proportionally, so it does not overshoot).
        v = 0;
        w = std::clamp(3.0 * d->turn_rad, -cfg_.max_angular_radps(), cfg_.max_angular_radps());
        turn_left_rad_ = d->turn_rad;
        turning = true;
        reason = LimitReason::kDetour;
      } else if (d) {
        v = std::min(v, d->speed_mps);  // the acceleration limit still holds
        w = std::clamp(v * d->curvature_per_m, -cfg_.max_angular_radps(), cfg_.max_angular_radps());
        // A turn-rate clamp tightens nothing: keep the arc, slow down on it.
        v = std::abs(d->curvature_per_m) > 1e-9 ? std::min(v, std::abs(w / d->curvature_per_m)) : v;
        reason = LimitReason::kDetour;
      }
    }
    // The target's own legs do not slow the robot (it follows at L_s), but
    // it never drives into them either.
    const bool touches_target =
        target && v > 0 && Path(scans, std::nullopt).FreeLength(w / v, true) <= 0;
    if (touches_target) {
      v = 0;
      reason = LimitReason::kObstacle;
    } else if (reason != LimitReason::kDetour) {
      LimitToCap(cap, &v, &w, &reason);
    }
  } else if (v < 0) {
    // Backing off from a target that came too close: only into space the
    // scan saw free behind.
    const double cap = path().sees_behind()
                           ? SpeedCap(path().FreeLength(w / v, false), cfg_.max_reverse_mps())
                           : 0;
    LimitToCap(cap, &v, &w, &reason);
  }
  // A turn in place is carried on only while the way forward stays blocked.
  if (!turning) turn_left_rad_ = 0;
  v_ = v;
  w_ = w;
  return Make(t, reason);
}

}  // namespace legd::following
