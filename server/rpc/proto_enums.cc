#include "server/rpc/proto_enums.h"

#include "absl/strings/strip.h"

namespace legd::rpc {

v1::LockState ToProto(following::LockState s) {
  switch (s) {
    case following::LockState::kUnlocked:
      return v1::LOCK_STATE_UNLOCKED;
    case following::LockState::kLocked:
      return v1::LOCK_STATE_LOCKED;
    case following::LockState::kOccluded:
      return v1::LOCK_STATE_OCCLUDED;
    case following::LockState::kLost:
      return v1::LOCK_STATE_LOST;
    case following::LockState::kSearching:
      return v1::LOCK_STATE_SEARCHING;
  }
  return v1::LOCK_STATE_UNSPECIFIED;
}

v1::LockEventKind ToProto(following::LockEvent::Kind k) {
  using K = following::LockEvent::Kind;
  switch (k) {
    case K::kLocked:
      return v1::LOCK_EVENT_KIND_LOCKED;
    case K::kReacquired:
      return v1::LOCK_EVENT_KIND_REACQUIRED;
    case K::kOccluded:
      return v1::LOCK_EVENT_KIND_OCCLUDED;
    case K::kLost:
      return v1::LOCK_EVENT_KIND_LOST;
    case K::kSearching:
      return v1::LOCK_EVENT_KIND_SEARCHING;
    case K::kReleased:
      return v1::LOCK_EVENT_KIND_RELEASED;
  }
  return v1::LOCK_EVENT_KIND_UNSPECIFIED;
}

v1::LimitReason ToProto(following::LimitReason r) {
  using R = following::LimitReason;
  switch (r) {
    case R::kNone:
      return v1::LIMIT_REASON_NONE;
    case R::kNoTarget:
      return v1::LIMIT_REASON_NO_TARGET;
    case R::kSpeedLimit:
      return v1::LIMIT_REASON_SPEED_LIMIT;
    case R::kAccelLimit:
      return v1::LIMIT_REASON_ACCEL_LIMIT;
    case R::kTurnLimit:
      return v1::LIMIT_REASON_TURN_LIMIT;
    case R::kSlowDown:
      return v1::LIMIT_REASON_SLOW_DOWN;
    case R::kObstacle:
      return v1::LIMIT_REASON_OBSTACLE;
    case R::kDetour:
      return v1::LIMIT_REASON_DETOUR;
    case R::kDisabled:
      return v1::LIMIT_REASON_DISABLED;
    case R::kEmergencyStop:
      return v1::LIMIT_REASON_EMERGENCY_STOP;
    case R::kDriverFault:
      return v1::LIMIT_REASON_DRIVER_FAULT;
    case R::kStaleScan:
      return v1::LIMIT_REASON_STALE_SCAN;
    case R::kShutdown:
      return v1::LIMIT_REASON_SHUTDOWN;
    case R::kInvalidSetpoint:
      return v1::LIMIT_REASON_INVALID_SETPOINT;
  }
  return v1::LIMIT_REASON_UNSPECIFIED;
}

std::string ShortName(following::LockState s) {
  return std::string(absl::StripPrefix(v1::LockState_Name(ToProto(s)), "LOCK_STATE_"));
}

std::string ShortName(following::LimitReason r) {
  return std::string(absl::StripPrefix(v1::LimitReason_Name(ToProto(r)), "LIMIT_REASON_"));
}

}  // namespace legd::rpc
