#pragma once

#include <cstdint>
#include <optional>

#include "absl/time/time.h"
#include "base/laser_scan.h"
#include "base/rigid2.h"
#include "legd/v1/following.pb.h"
#include "server/following/detour_planner.h"
#include "server/following/follow_target.h"
#include "server/following/limit_reason.h"
#include "server/following/spring_damper.h"
#include "server/following/stop_zone.h"
#include "server/following/surroundings.h"
#include "server/following/swept_path.h"
#include "server/following/velocity_limiter.h"

namespace legd::following {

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

// The person-following controller (docs/following.md), in three stages
// run once per scan, in the manner of Nav2's controller → velocity smoother
// → collision monitor: the paper's dynamic model (Eq. 9) as a spring-damper
// (SpringDamper), the acceleration, speed and turn-rate limits
// (VelocityLimiter), then the stop zone from the scans with its detours
// (StopZone, DetourPlanner). The setpoint's limit reason is decided from
// the stages' outcomes in one place (DecideLimitReason). Pure; time comes
// with each call. Scans are in the LiDAR's frame and the controller works
// in the base's: `sensor_on_base` is where the LiDAR sits on the base
// (robot.sensor_*; the default, at the base origin looking ahead).
class FollowingController {
 public:
  explicit FollowingController(const v1::FollowingControllerConfig& config,
                               const Rigid2& sensor_on_base = {});
  // New limits and stop zone from the next step on; the robot's current
  // velocity stays, so a change of the acceleration limits or a higher
  // speed limit ramps as usual, while a speed limit below the current
  // speed holds at the next step (the speed clamp comes after the
  // acceleration limit: the safe side).
  void set_config(const v1::FollowingControllerConfig& config);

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
  VelocitySetpoint Make(absl::Time t, LimitReason reason) const;

  double track_width_m_;  // for the wheel speeds; the stages hold the rest
  const Rigid2 sensor_on_base_;
  SpringDamper model_;
  VelocityLimiter limiter_;
  Surroundings::Config surroundings_;
  DetourPlanner planner_;
  StopZone stop_zone_;
  BaseVelocity velocity_;  // the last setpoint's
  std::optional<absl::Time> last_;
};

}  // namespace legd::following
