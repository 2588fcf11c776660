#pragma once

#include <cstdint>
#include <optional>

#include "absl/time/time.h"
#include "server/following/following_controller.h"
#include "server/following/target_lock.h"
#include "server/tracking/people_tracker.h"

namespace legd::following {

// The lock as clients see it: its state, the latest event (numbered, so a
// client that missed frames knows it missed events), the switches, and the
// scan it was updated with.
struct LockSnapshot {
  LockStatus lock;
  std::optional<LockEvent> last_event;
  uint64_t event_count = 0;
  absl::Time last_event_time;
  bool following_enabled = false;
  bool emergency_stop = false;
  uint64_t scan_sequence = 0;
  absl::Time scan_acquisition_time;
  // The sensor in the fixed frame at that scan (unset without odometry).
  std::optional<Rigid2> sensor_pose;
};

// Where following reports what it does (the API's publish hub). Called
// from the scan thread, the motor loop and RPC threads; must not block.
class FollowingListener {
 public:
  virtual ~FollowingListener() = default;
  virtual void OnTargetLock(const LockSnapshot& lock) = 0;
  // What the motor loop sent: every new scan's setpoint, and every change
  // the loop makes on its own (e-stop, stale scans, faults, shutdown).
  virtual void OnSetpoint(const VelocitySetpoint& sent) = 0;
};

}  // namespace legd::following
