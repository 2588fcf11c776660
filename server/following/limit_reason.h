#pragma once

namespace legd::following {

// Why a setpoint is what it is (the strongest limit that applied).
enum class LimitReason {
  kNone,        // the model's command, within every limit
  kNoTarget,    // no locked target: coming to a stop
  kSpeedLimit,  // max_linear_mps / max_reverse_mps
  kAccelLimit,  // max_linear_accel_mps2
  kTurnLimit,   // max_angular_radps or max_angular_accel_radps2
  kSlowDown,    // something in the stop zone ahead: slowing
  kObstacle,    // something too close ahead (or behind, reversing): stopped
  kDetour,      // something in the way: steering around it
  kDisabled,    // following switched off
  kEmergencyStop,
  kDriverFault,
  kStaleScan,  // the latest scan arrived too long ago (setpoint_timeout_scan_periods)
  kShutdown,
  kInvalidSetpoint,  // the controller produced a non-finite number: zero instead
};
const char* LimitReasonName(LimitReason r);

// Which of the velocity limiter's limits changed the model's command
// (VelocityLimiter::Limit).
struct LimiterOutcome {
  bool accel = false;       // max_linear_accel_mps2
  bool turn_accel = false;  // max_angular_accel_radps2
  bool speed = false;       // max_linear_mps, max_reverse_mps or the target's own cap
  bool turn_rate = false;   // max_angular_radps
};

// The one place a following step's reason is decided, from what each stage
// did: the stop zone's verdict (kNone, kSlowDown, kObstacle or kDetour)
// outranks everything; without a target the robot is coming to a stop;
// then the limit applied last wins (the turn rate after the speed after
// the accelerations).
LimitReason DecideLimitReason(bool has_target, const LimiterOutcome& limiter,
                              LimitReason stop_zone);

}  // namespace legd::following
