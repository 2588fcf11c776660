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

// Target lock + following controller, once per scan: updates the lock with
// the scan's people and turns the locked target into a velocity setpoint
// (zero while following is off, held, or nothing is locked). Lock requests
// act at once on the people of the latest scan, so a client hears at once
// whether its track id exists. Not thread-safe: the daemon calls it under
// its own lock from the scan thread and the RPC threads.
class Follower {
 public:
  // `sensor_on_base`: where the LiDAR sits on the robot (robot.sensor_*);
  // people and scans come in its frame, the controller works in the base's.
  Follower(const v1::FollowingConfig& config, const Rigid2& sensor_on_base);

  struct Output {
    VelocitySetpoint setpoint;
    std::vector<LockEvent> events;
    LockStatus lock;
  };
  // `sensor_pose` is the sensor in the fixed frame (odometry; nullopt
  // without): its heading takes the target's velocity along the line of
  // sight, and the robot drives towards an occluded target's prediction only
  // with it (FollowingConfig.follow_prediction).
  Output Step(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
              const LaserScan& scan, const std::optional<Rigid2>& sensor_pose);
  // On a robot with several LiDARs: `people` in the frame at sensor_on_base
  // (the base), `scan` the one this step comes from, and `stop_zone` the
  // latest scans of the LiDARs that watch the stop zone.
  Output Step(absl::Time t, const std::vector<tracking::TrackedPerson>& people,
              const LaserScan& scan, const std::vector<MountedScan>& stop_zone,
              const std::optional<Rigid2>& sensor_pose);

  // On the latest Step's people, at its time. NOT_FOUND when the track is
  // not a confirmed person there (or, for nearest, nobody is in range).
  absl::Status Lock(uint64_t track_id, std::vector<LockEvent>* events);
  absl::Status LockNearest(std::vector<LockEvent>* events);
  void Release(std::vector<LockEvent>* events);

  void SetEnabled(bool on) {
    if (on != enabled_) saw_target_ = false;
    enabled_ = on;
  }
  bool enabled() const { return enabled_; }
  // While held (e-stop, driver fault) the setpoint is an immediate zero with
  // `reason` and the controller restarts from rest afterwards, so motion
  // resumes within the acceleration limits.
  void Hold(std::optional<LimitReason> reason) {
    if (reason) saw_target_ = false;
    hold_ = reason;
  }
  // The controller starts from rest at the next step, as after a hold: for
  // an e-stop or a fault that came and went between two steps.
  void RestartFromRest() {
    saw_target_ = false;
    controller_.Stop(last_t_, LimitReason::kEmergencyStop);
  }

  const LockStatus& lock() const { return lock_.status(); }

  // Daemon.UpdateConfig: new settings from the next step on; the lock, the
  // controller's state and whether following is on stay.
  void set_config(const v1::FollowingConfig& config) {
    cfg_ = config;
    lock_.set_config(config.lock());
    controller_.set_config(config.controller());
  }

 private:
  // The target as the controller sees it, in the base frame: the locked
  // one, or while OCCLUDED its prediction (follow_prediction, with a pose).
  std::optional<FollowTarget> Target(const LockStatus& lock,
                                     const std::optional<Rigid2>& sensor_pose) const;

  v1::FollowingConfig cfg_;
  const Rigid2 sensor_on_base_;
  TargetLock lock_;
  FollowingController controller_;
  bool enabled_;
  bool lock_on_start_pending_;
  std::optional<LimitReason> hold_;
  // The target was seen (LOCKED) since following was last held or switched
  // on: only then does the robot move for a target it cannot see, so it
  // never sets off after an e-stop towards someone nobody sees.
  bool saw_target_ = false;
  std::vector<tracking::TrackedPerson> last_people_;
  absl::Time last_t_ = absl::InfinitePast();
};

}  // namespace legd::following
