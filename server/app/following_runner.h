#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "base/clock.h"
#include "base/hand_off_thread.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "base/state_set.h"
#include "drivers/bag/annotated_bag.h"
#include "drivers/motors/diff_drive_odometry.h"
#include "drivers/motors/motor_interface.h"
#include "legd/v1/config.pb.h"
#include "server/daemon/component_registry.h"
#include "server/following/follower.h"
#include "server/following/following_listener.h"
#include "server/following/setpoint_guard.h"
#include "server/pipeline/perception_pipeline.h"
#include "server/rpc/following_control_interface.h"

namespace legd::app {

// Following in the daemon. On the scan thread, the lock and the controller
// turn each scan's people into a setpoint; on its own thread, the motion
// loop sends the guarded setpoint to the motors at 100 Hz and at once when a
// scan brings a new one (no sooner than 2 ms after the last write), so the
// wheels stop on stale scans, a lost target, e-stop, a motor fault and
// shutdown even when no scan comes. Lock events are logged and counted.
//
// Two locks, never held together: the scan side's (the follower, held for
// a whole controller step) and the motion side's (the guard, the fault and
// e-stop state, held for microseconds). The motion loop and an e-stop take
// only the second, so neither ever waits for a controller step; what the
// loop sent reaches the API's subscribers through a relay thread, so it
// never waits for them either. Every freshness and timeout decision is on
// the clock's monotonic reading, from each scan's arrival on this host.
class FollowingRunner final : public rpc::FollowingControlInterface {
 public:
  // One LiDAR as following sees it: where it sits on the base and whether
  // it watches the stop zone (the motion rule then holds for its data).
  struct Lidar {
    Rigid2 on_base;
    bool watches_stop_zone = true;
  };
  // `listener` (may be null, not owned) hears every lock update and every
  // setpoint sent. `robot` places the frame people come in on the base (the
  // LiDAR's with one; with several, robot.sensor_* is zero: the base).
  // `lidars`: the robot's LiDARs, by the index OnScan gets (empty: one, at
  // robot.sensor_*).
  FollowingRunner(const v1::FollowingConfig& config, const v1::RobotConfig& robot,
                  std::unique_ptr<motors::MotorInterface> motors, const Clock* clock,
                  metrics::Registry* metrics, daemon::ComponentRegistry* components,
                  following::FollowingListener* listener = nullptr, std::vector<Lidar> lidars = {});
  ~FollowingRunner() override;  // Stop()

  // `alive`, if set, is called by the motion loop after each turn whose
  // motor write returned, with the monotonic time (MotionWatchdog::Alive):
  // nothing that can block.
  void Start(std::function<void(MonoTime)> alive = nullptr);
  // Zero to the motors, then the loop ends. Idempotent.
  void Stop();

  // From the scan thread, after the pipeline; `scan_sequence` numbers the
  // scans the daemon processed (the API's scan_sequence); `arrival`: when
  // the scan arrived on this host (ArrivalOf), the only time its setpoint
  // ages from. `lidar`: which LiDAR the scan is from; `frame.sensor_pose`
  // and the people are in the frame `robot` placed.
  void OnScan(const ScanFrame& frame, const pipeline::PipelineOutput& out, uint64_t scan_sequence,
              MonoTime arrival, size_t lidar = 0);

  // Control (any thread). Locks act on the latest scan's people: NOT_FOUND
  // when the track is not a confirmed person there.
  absl::Status LockTrack(uint64_t track_id) override;
  absl::Status LockNearest() override;
  void Release() override;
  void SetEnabled(bool on) override;
  // Latched zero to the wheels; the controller restarts from rest after.
  // Setting it returns once a zero computed after the call has been
  // written to the motors (and acknowledged, where they acknowledge):
  // UNAVAILABLE when that write failed, DEADLINE_EXCEEDED when the motion
  // loop did not answer within a second. It stays set whatever the result.
  absl::Status SetEmergencyStop(bool on, const std::string& reason) override;

  following::LockSnapshot Snapshot() const override;
  // Daemon.UpdateConfig's following part, between two controller steps.
  void UpdateConfig(const v1::FollowingConfig& config) ABSL_LOCKS_EXCLUDED(follow_mu_);
  following::VelocitySetpoint LastSent() const;
  // What the motion loop would send now (for tests and status).
  following::VelocitySetpoint CommandNow() const;

  // One part of the heartbeat line.
  std::string Summary() const;
  // The pose in the odometry frame of a LiDAR at `on_base` from wheel
  // odometry (motors with encoders: the base's pose, then the mounting
  // pose), for sources that have no odometry of their own; nullopt
  // otherwise. Without `on_base`: of the frame `robot` placed.
  std::optional<Rigid2> OdometryPose(const Rigid2& on_base) const;
  std::optional<Rigid2> OdometryPose() const { return OdometryPose(sensor_on_base_); }

 private:
  struct StopWait {
    const FollowingRunner* runner;
    uint64_t ticket;
  };
  static bool StopAnswered(StopWait* w) ABSL_NO_THREAD_SAFETY_ANALYSIS;
  // What an e-stop with `ticket` answers once StopAnswered holds.
  absl::Status StopResultLocked(uint64_t ticket) const ABSL_SHARED_LOCKS_REQUIRED(motion_mu_);

  void Loop();
  // One tick: the guarded command written, then bookkeeping. Returns
  // whether the loop goes on; `took_setpoint`: the command holds a scan's
  // setpoint that had woken the loop.
  bool Tick(int tick, std::optional<following::VelocitySetpoint>* published, bool* took_setpoint);
  void ReadOdometry();
  // Logs and counts `events`, records them in the snapshot; then tells the
  // listener (outside the locks).
  void Report(const std::vector<following::LockEvent>& events)
      ABSL_LOCKS_EXCLUDED(follow_mu_, motion_mu_);
  void RecordEventsLocked(const std::vector<following::LockEvent>& events)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(follow_mu_);
  void UpdateHoldLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(motion_mu_);
  // The scans the controller's stop zone is made of, with `scan` (LiDAR
  // `lidar`'s) the newest of its LiDAR.
  std::vector<following::MountedScan> StopZoneLocked(const LaserScan& scan, size_t lidar)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(follow_mu_);
  bool LoopShouldWake() const ABSL_SHARED_LOCKS_REQUIRED(motion_mu_) {
    return StopWakes() || setpoint_wake_;
  }
  // What wakes the loop at once, even right after a write: shutdown, e-stop.
  bool StopWakes() const ABSL_SHARED_LOCKS_REQUIRED(motion_mu_) { return stop_ || loop_wake_; }
  bool StopPendingLocked() const ABSL_SHARED_LOCKS_REQUIRED(motion_mu_) {
    return stops_answered_ < stop_requests_;
  }
  // The motors' gate (MotorInterface::SetMotionGate): how much longer the
  // wheels may move on the command being written.
  absl::Duration MotionLeft() ABSL_LOCKS_EXCLUDED(motion_mu_);
  void SetDriverFaultLocked(const absl::Status& why) ABSL_EXCLUSIVE_LOCKS_REQUIRED(motion_mu_);
  // After a successful command: clears a fault once the motors have been
  // healthy for a while.
  void NoteMotorsHealthyLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(motion_mu_);

  const Clock* clock_;
  // The follower's time for a scan: its arrival as steady wall time, so
  // neither a sensor stamp nor a step of the wall clock moves the lock's
  // timeouts or the controller's integration.
  const SteadyWallTime follow_time_;
  const Rigid2 sensor_on_base_;
  const std::unique_ptr<motors::MotorInterface> motors_;
  daemon::ComponentRegistry* components_;
  following::FollowingListener* const listener_;

  // The scan side.
  mutable legd::Mutex follow_mu_;
  following::Follower follower_ ABSL_GUARDED_BY(follow_mu_);
  following::LockSnapshot snapshot_ ABSL_GUARDED_BY(follow_mu_);
  const std::vector<Lidar> lidars_;
  // With several LiDARs, each one's latest scan (the stop zone is made of
  // those that watch it); with one, the scan at hand is the stop zone.
  std::vector<std::optional<LaserScan>> latest_scans_ ABSL_GUARDED_BY(follow_mu_);
  absl::Time last_step_time_ ABSL_GUARDED_BY(follow_mu_) = absl::InfinitePast();
  uint64_t stepped_epoch_ ABSL_GUARDED_BY(follow_mu_) = 0;  // the guard's epoch at the last step

  // The motion side.
  mutable legd::Mutex motion_mu_;
  following::SetpointGuard guard_ ABSL_GUARDED_BY(motion_mu_);
  // What the follower holds the controller at (e-stop, fault), applied
  // before its next step.
  std::optional<following::LimitReason> hold_ ABSL_GUARDED_BY(motion_mu_);
  following::VelocitySetpoint sent_ ABSL_GUARDED_BY(motion_mu_);
  absl::Status last_write_ ABSL_GUARDED_BY(motion_mu_);  // of sent_
  bool driver_fault_ ABSL_GUARDED_BY(motion_mu_) = false;
  std::optional<MonoTime> healthy_since_ ABSL_GUARDED_BY(motion_mu_);
  motors::DiffDriveOdometry odometry_ ABSL_GUARDED_BY(motion_mu_);
  bool odometry_valid_ ABSL_GUARDED_BY(motion_mu_) = false;
  bool stop_ ABSL_GUARDED_BY(motion_mu_) = false;
  bool loop_wake_ ABSL_GUARDED_BY(motion_mu_) = false;
  // A scan's new setpoint: the loop sends it at once and restarts its grid.
  bool setpoint_wake_ ABSL_GUARDED_BY(motion_mu_) = false;
  // The driver abandoned a command (Preempt): the next one written is a
  // zero, whatever the guard says.
  bool zero_next_ ABSL_GUARDED_BY(motion_mu_) = false;
  bool loop_done_ ABSL_GUARDED_BY(motion_mu_) = false;
  // E-stops asked for, and the newest one a written zero answered, with
  // that write's result.
  uint64_t stop_requests_ ABSL_GUARDED_BY(motion_mu_) = 0;
  uint64_t stops_answered_ ABSL_GUARDED_BY(motion_mu_) = 0;
  absl::Status stop_result_ ABSL_GUARDED_BY(motion_mu_);
  bool has_encoders_ = true;  // motion loop thread only
  // The setpoints the loop sent, to the listener (the API's publish hub);
  // and what the loop reports (log lines, the motors' status), each off
  // the loop's thread so that it never waits for their consumers.
  std::optional<HandOffThread<following::VelocitySetpoint>> relay_;
  HandOffThread<std::function<void()>> reports_{[](std::function<void()>& report) { report(); }};
  std::function<void(MonoTime)> alive_;  // set before the loop starts
  std::thread thread_;

  // legd_lock_state, one series per state; set under follow_mu_.
  void SetLockStateLocked(following::LockState state) ABSL_EXCLUSIVE_LOCKS_REQUIRED(follow_mu_);
  metrics::StateSet lock_state_;
  std::optional<following::LockState> shown_lock_state_ ABSL_GUARDED_BY(follow_mu_);
  metrics::Gauge* emergency_stop_;
  metrics::Gauge* following_enabled_;
  metrics::Gauge* linear_;
  metrics::Gauge* angular_;
  metrics::Gauge* left_;
  metrics::Gauge* right_;
  metrics::Family<metrics::Counter>* events_;
  metrics::Counter* motor_faults_;
  metrics::Gauge* motor_fault_;
  metrics::Gauge* setpoint_age_;
  metrics::Histogram* follow_latency_;
  metrics::Histogram* loop_period_;
  metrics::Histogram* stop_latency_;
};

}  // namespace legd::app
