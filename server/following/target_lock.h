#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "legd/v1/following.pb.h"
#include "server/tracking/people_tracker.h"

namespace legd::following {

enum class LockState { kUnlocked, kLocked, kOccluded, kLost };
const char* LockStateName(LockState s);

// Something the lock did that a client must hear about: the target never
// changes silently.
struct LockEvent {
  enum class Kind { kLocked, kReacquired, kOccluded, kLost, kReleased };
  Kind kind;
  uint64_t track_id = 0;           // the (new) target track
  uint64_t previous_track_id = 0;  // kReacquired: the track it was before
  std::string reason;
};
const char* LockEventName(LockEvent::Kind k);

struct LockStatus {
  LockState state = LockState::kUnlocked;
  uint64_t track_id = 0;
  // Last known (LOCKED) or predicted (OCCLUDED) target, fixed frame.
  double x = 0, y = 0, vx = 0, vy = 0;
  // In the latest scan's sensor frame; valid while LOCKED.
  double range_m = 0, bearing_rad = 0, sensor_x = 0, sensor_y = 0;
  // Gate values of the latest update (the paper's Δθ/Δt and L_p).
  double bearing_rate_radps = 0, displacement_m = 0;
  absl::Time since;  // when the state was entered
};

// Locks onto one tracked person and keeps the lock while the paper's gates
// hold (§2.3: bearing rate below δc, displacement per interval below δf).
// A vanished target or a broken gate makes the lock OCCLUDED; it is
// re-acquired by a confirmed track near the predicted position - never by a
// track that was seen beside the target in the last 10 s, which is someone
// else - reported as an explicit event, and becomes LOST after a timeout. Pure: time comes with
// each update.
class TargetLock {
 public:
  explicit TargetLock(const v1::TargetLockConfig& config) : cfg_(config) {}

  // NOT_FOUND when the track is not a confirmed person of `people`.
  absl::Status Lock(uint64_t track_id, const std::vector<tracking::TrackedPerson>& people, absl::Time t,
                    std::vector<LockEvent>* events);
  // The nearest confirmed person within max_lock_range_m; NOT_FOUND if none.
  absl::Status LockNearest(const std::vector<tracking::TrackedPerson>& people, absl::Time t,
                           std::vector<LockEvent>* events);
  void Release(absl::Time t, std::vector<LockEvent>* events);

  // One scan's people (fixed frame positions, sensor-frame positions).
  void Update(absl::Time t, const std::vector<tracking::TrackedPerson>& people, std::vector<LockEvent>* events);

  const LockStatus& status() const { return status_; }

 private:
  void Take(const tracking::TrackedPerson& p, absl::Time t);
  void Enter(LockState s, absl::Time t);

  const v1::TargetLockConfig cfg_;
  LockStatus status_;
  absl::Time last_seen_;
  // Tracks seen at the same time as the target while it was LOCKED: other
  // people, who never re-acquire it — unless first seen beside it.
  struct Other {
    absl::Time last_seen;
    bool first_seen_beside = false;
  };
  std::map<uint64_t, Other> others_;
};

}  // namespace legd::following
