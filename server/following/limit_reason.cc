#include "server/following/limit_reason.h"

namespace legd::following {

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

LimitReason DecideLimitReason(bool has_target, const LimiterOutcome& limiter,
                              LimitReason stop_zone) {
  if (stop_zone != LimitReason::kNone) return stop_zone;
  if (!has_target) return LimitReason::kNoTarget;
  if (limiter.turn_rate) return LimitReason::kTurnLimit;
  if (limiter.speed) return LimitReason::kSpeedLimit;
  if (limiter.accel) return LimitReason::kAccelLimit;
  if (limiter.turn_accel) return LimitReason::kTurnLimit;
  return LimitReason::kNone;
}

}  // namespace legd::following
