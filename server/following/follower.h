#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "legd/v1/following.pb.h"
#include "server/following/following_controller.h"
#include "server/following/target_lock.h"
#include "server/tracking/people_tracker.h"

namespace legd::following {

// Target lock + following controller, once per scan: applies pending lock
// requests, updates the lock with the scan's people, and turns the locked
// target into a velocity setpoint (zero while following is off or nothing
// is locked). Not thread-safe: the daemon calls it from the scan thread and
// queues requests from RPC threads under its own lock.
class Follower {
 public:
  explicit Follower(const v1::FollowingConfig& config);

  struct Output {
    VelocitySetpoint setpoint;
    std::vector<LockEvent> events;
    LockStatus lock;
  };
  // `sensor_yaw` is the sensor's heading in the fixed frame (odometry), to
  // project the target's velocity onto the robot's heading.
  Output Step(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
              const perception::LaserScan& scan, double sensor_yaw);

  // Requests, applied at the next Step.
  void RequestLock(uint64_t track_id) { request_ = Request{Request::kTrack, track_id}; }
  void RequestLockNearest() { request_ = Request{Request::kNearest, 0}; }
  void RequestRelease() { request_ = Request{Request::kRelease, 0}; }
  void SetEnabled(bool on) { enabled_ = on; }
  bool enabled() const { return enabled_; }
  // Why the last request failed ("" when it did not).
  const std::string& last_request_error() const { return request_error_; }

 private:
  struct Request {
    enum Kind { kTrack, kNearest, kRelease } kind;
    uint64_t track_id;
  };
  const v1::FollowingConfig cfg_;
  TargetLock lock_;
  FollowingController controller_;
  bool enabled_;
  bool lock_on_start_pending_;
  std::optional<Request> request_;
  std::string request_error_;
};

}  // namespace legd::following
