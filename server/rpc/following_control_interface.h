#pragma once

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "server/following/following_listener.h"

namespace legd::rpc {

// What the Following service controls (the daemon's FollowingRunner).
class FollowingControlInterface {
 public:
  virtual ~FollowingControlInterface() = default;
  // NOT_FOUND when the track is not a confirmed person of the latest scan.
  virtual absl::Status LockTrack(uint64_t track_id) = 0;
  virtual absl::Status LockNearest() = 0;
  virtual void Release() = 0;
  virtual void SetEnabled(bool on) = 0;
  // Setting returns once the zero is on its way to the wheels, or why not
  // (docs/reliability.md); the stop is latched whatever the result.
  virtual absl::Status SetEmergencyStop(bool on, const std::string& reason) = 0;
  virtual following::LockSnapshot Snapshot() const = 0;
};

}  // namespace legd::rpc
