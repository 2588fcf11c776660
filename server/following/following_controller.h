#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>

#include "absl/time/time.h"
#include "base/laser_scan.h"
#include "base/rigid2.h"
#include "legd/v1/following.pb.h"
#include "server/following/navigation_field.h"
#include "server/following/swept_path.h"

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

struct VelocitySetpoint {
  absl::Time time;  // of the scan it was computed from (its last beam)
  // The scan it came from (the latest one, for the motor loop's zeros).
  uint64_t scan_sequence = 0;
  absl::Time scan_acquisition_time;
  double linear_mps = 0;
  double angular_radps = 0;  // counter-clockwise
  double left_wheel_mps = 0;
  double right_wheel_mps = 0;
  LimitReason limit_reason = LimitReason::kNone;
};

// The locked target as the controller needs it, in the robot's base frame
// (x forward from the base origin, the centre of the footprint and of turns
// in place).
struct FollowTarget {
  double x_m = 0, y_m = 0;
  // The target's own speed away along the line of sight (fixed frame),
  // times cos θ: the damper acts on the robot's speed relative to it. A
  // target walking past the robot's side neither comes nor goes.
  double forward_speed_mps = 0;
  // false: the target is predicted, not seen (the lock is OCCLUDED or
  // SEARCHING): no scan point is taken for its legs. The robot drives no
  // faster than max_linear_mps either way (0: it only turns).
  bool seen = true;
  double max_linear_mps = std::numeric_limits<double>::infinity();
};

// The person-following controller (docs/following.md): the paper's dynamic
// model (Eq. 9) as a spring-damper that holds the safe distance L_s and
// turns towards the target, then the limits (speed, acceleration, turn
// rate), then the stop zone from the scan. Run once per scan; pure, time
// comes with each call. Scans are in the LiDAR's frame and the controller
// works in the base's: `sensor_on_base` is where the LiDAR sits on the base
// (robot.sensor_*; the default, at the base origin looking ahead).
class FollowingController {
 public:
  explicit FollowingController(const v1::FollowingControllerConfig& config,
                               const Rigid2& sensor_on_base = {})
      : cfg_(config), sensor_on_base_(sensor_on_base) {}
  // New limits and stop zone from the next step on; the robot's current
  // velocity stays, so a change of the acceleration limits or a higher
  // speed limit ramps as usual, while a speed limit below the current
  // speed holds at the next step (the speed clamp comes after the
  // acceleration limit: the safe side).
  void set_config(const v1::FollowingControllerConfig& config) { cfg_ = config; }

  // `target` empty: decelerate to a stop within the acceleration limits.
  VelocitySetpoint Update(absl::Time t, const std::optional<FollowTarget>& target,
                          const LaserScan& scan) {
    return Update(t, target, {MountedScan{&scan, sensor_on_base_}});
  }
  // With the latest scans of every LiDAR that watches the stop zone, each
  // at its own mounting pose.
  VelocitySetpoint Update(absl::Time t, const std::optional<FollowTarget>& target,
                          const std::vector<MountedScan>& scans);
  // An immediate zero (e-stop, fault, disabled, shutdown); the model's
  // state resets so motion restarts from rest.
  VelocitySetpoint Stop(absl::Time t, LimitReason reason);

  // Free travel straight ahead before the footprint, widened by the stop
  // margin, touches a scan point, ignoring points within 0.35 m of `target`
  // (its legs). +inf if clear.
  double FreeDistanceAhead(const LaserScan& scan, const std::optional<FollowTarget>& target) const;

 private:
  struct Detour {
    double speed_mps;
    double curvature_per_m;
    double turn_rad;  // non-zero: turn in place by this much first
  };
  VelocitySetpoint Make(absl::Time t, LimitReason reason) const;
  SweptPath Path(const std::vector<MountedScan>& scans,
                 const std::optional<FollowTarget>& target) const;
  // The speed allowed with `free_m` of free path (SweptPath::FreeLength):
  // zero at none, rising linearly over the slow-down distance to `max_mps`.
  double SpeedCap(double free_m, double max_mps) const;
  // The navigation field round the scan's points other than the target's legs.
  NavigationField Field(const std::vector<MountedScan>& scans, const FollowTarget& target) const;
  // Where the model steers: the target's bearing, or, when something stands
  // between the robot and its place, the way round it.
  // `path` and `field` build the step's swept path and navigation field on
  // first use (one build per step, shared with the detour search).
  double Bearing(const FollowTarget& target, const std::function<const SweptPath&()>& path,
                 const std::function<const NavigationField&()>& field) const;
  // The way round what blocks the model's arc (at `v_mps`, capped to
  // `cap_mps` on it), or nullopt to keep that arc and slow down on it.
  std::optional<Detour> ChooseDetour(const SweptPath& path, const NavigationField& field,
                                     const FollowTarget& target, double model_curvature_per_m,
                                     double v_mps, double cap_mps) const;

  v1::FollowingControllerConfig cfg_;
  const Rigid2 sensor_on_base_;
  double v_ = 0, w_ = 0;
  double turn_left_rad_ = 0;  // of a turn in place chosen as a detour
  std::optional<absl::Time> last_;
};

}  // namespace legd::following
