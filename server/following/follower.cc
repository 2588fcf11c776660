#include "server/following/follower.h"

#include <algorithm>
#include <cmath>

namespace legd::following {

Follower::Follower(const v1::FollowingConfig& config, const Rigid2& sensor_on_base)
    : cfg_(config),
      sensor_on_base_(sensor_on_base),
      lock_(config.lock()),
      controller_(config.controller(), sensor_on_base),
      enabled_(config.enabled_on_start()),
      lock_on_start_pending_(config.lock().lock_on_start() == v1::LOCK_ON_START_NEAREST) {}

Follower::Output Follower::Step(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
                                const LaserScan& scan, const std::optional<Rigid2>& sensor_pose) {
  return Step(t, people, scan, {MountedScan{&scan, sensor_on_base_}}, sensor_pose);
}

Follower::Output Follower::Step(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
                                const LaserScan& scan, const std::vector<MountedScan>& stop_zone,
                                const std::optional<Rigid2>& sensor_pose) {
  Output out;
  last_people_ = people;
  last_t_ = t;
  if (lock_on_start_pending_ && lock_.LockNearest(people, t, &out.events).ok()) {
    lock_on_start_pending_ = false;
  }
  if (out.events.empty()) lock_.Update(t, people, &out.events);
  out.lock = lock_.status();
  if (out.lock.state == LockState::kLocked && !hold_ && enabled_) saw_target_ = true;
  if (out.lock.state == LockState::kUnlocked || out.lock.state == LockState::kLost)
    saw_target_ = false;
  if (hold_ || !enabled_) {
    out.setpoint = controller_.Stop(t, hold_.value_or(LimitReason::kDisabled));
  } else {
    out.setpoint = controller_.Update(t, Target(out.lock, sensor_pose), stop_zone);
  }
  out.setpoint.scan_sequence = scan.sequence;
  out.setpoint.scan_acquisition_time = scan.acquisition_time;
  return out;
}

std::optional<FollowTarget> Follower::Target(const LockStatus& lock,
                                             const std::optional<Rigid2>& sensor_pose) const {
  FollowTarget ft;
  if (lock.state == LockState::kLocked) {
    sensor_on_base_.Apply(lock.sensor_x, lock.sensor_y, &ft.x_m, &ft.y_m);
  } else if (((lock.state == LockState::kOccluded && cfg_.follow_prediction()) ||
              lock.state == LockState::kSearching) &&
             sensor_pose && saw_target_) {
    // Where the target should be by now (OCCLUDED: slower as that guess
    // ages, to a stop when the lock gives up), or where it was last
    // expected (SEARCHING: turning towards it only).
    double sx, sy;
    sensor_pose->Inverse().Apply(lock.predicted_x, lock.predicted_y, &sx, &sy);
    sensor_on_base_.Apply(sx, sy, &ft.x_m, &ft.y_m);
    ft.seen = false;
    const double occluded_s = absl::ToDoubleSeconds(last_t_ - lock.since);
    const double timeout_s = cfg_.lock().occluded_timeout_s();
    ft.max_linear_mps = lock.state == LockState::kSearching || !(timeout_s > 0)
                            ? 0.0
                            : cfg_.controller().max_linear_mps() *
                                  std::clamp(1.0 - occluded_s / timeout_s, 0.0, 1.0);
  } else {
    return std::nullopt;
  }
  // The target's speed away along the line of sight, as the robot's
  // heading sees it (× cos θ). Its speed along the robot's heading instead
  // made the robot back away from a target walking past its side.
  const double d = std::hypot(ft.x_m, ft.y_m);
  if (d > 1e-6) {
    const double base_yaw = (sensor_pose ? sensor_pose->yaw : 0.0) - sensor_on_base_.yaw;
    const double bearing = base_yaw + std::atan2(ft.y_m, ft.x_m);
    const double away_mps = lock.vx * std::cos(bearing) + lock.vy * std::sin(bearing);
    ft.forward_speed_mps = away_mps * ft.x_m / d;
  }
  return ft;
}

absl::Status Follower::Lock(uint64_t track_id, std::vector<LockEvent>* events) {
  lock_on_start_pending_ = false;
  return lock_.Lock(track_id, last_people_, last_t_, events);
}

absl::Status Follower::LockNearest(std::vector<LockEvent>* events) {
  lock_on_start_pending_ = false;
  return lock_.LockNearest(last_people_, last_t_, events);
}

void Follower::Release(std::vector<LockEvent>* events) {
  lock_on_start_pending_ = false;
  lock_.Release(last_t_, events);
}

}  // namespace legd::following
