#include "server/following/follower.h"

#include <cmath>

namespace legd::following {

Follower::Follower(const v1::FollowingConfig& config)
    : cfg_(config),
      lock_(config.lock()),
      controller_(config.controller()),
      enabled_(config.enabled_on_start()),
      lock_on_start_pending_(config.lock().lock_on_start() == v1::LOCK_ON_START_NEAREST) {}

Follower::Output Follower::Step(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
                                const perception::LaserScan& scan, double sensor_yaw) {
  Output out;
  if (request_) {
    absl::Status s;
    switch (request_->kind) {
      case Request::kTrack: s = lock_.Lock(request_->track_id, people, t, &out.events); break;
      case Request::kNearest: s = lock_.LockNearest(people, t, &out.events); break;
      case Request::kRelease: lock_.Release(t, &out.events); break;
    }
    request_error_ = s.ok() ? "" : std::string(s.message());
    request_.reset();
  } else if (lock_on_start_pending_ && lock_.LockNearest(people, t, &out.events).ok()) {
    lock_on_start_pending_ = false;
  }
  if (out.events.empty()) lock_.Update(t, people, &out.events);
  out.lock = lock_.status();
  if (!enabled_) {
    out.setpoint = controller_.Stop(t, LimitReason::kDisabled);
    return out;
  }
  std::optional<FollowTarget> target;
  if (out.lock.state == LockState::kLocked) {
    FollowTarget ft;
    ft.x_m = out.lock.sensor_x;
    ft.y_m = out.lock.sensor_y;
    ft.forward_speed_mps = out.lock.vx * std::cos(sensor_yaw) + out.lock.vy * std::sin(sensor_yaw);
    target = ft;
  }
  out.setpoint = controller_.Update(t, target, scan);
  return out;
}

}  // namespace legd::following
