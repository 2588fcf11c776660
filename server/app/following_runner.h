#pragma once

#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "server/common/mutex.h"
#include "drivers/bag/annotated_bag.h"
#include "drivers/motors/diff_drive_odometry.h"
#include "drivers/motors/motor_interface.h"
#include "legd/v1/config.pb.h"
#include "server/common/clock.h"
#include "server/daemon/component_registry.h"
#include "server/following/follower.h"
#include "server/following/following_listener.h"
#include "server/following/setpoint_guard.h"
#include "server/metrics/metrics.h"
#include "server/pipeline/perception_pipeline.h"
#include "server/rpc/following_control_interface.h"

namespace legd {

// Following in the daemon: on the scan thread, the lock and the controller
// turn each scan's people into a setpoint; on its own thread, the motion
// loop sends the guarded setpoint to the motors at 100 Hz, so the wheels
// stop on stale scans, a lost target, e-stop, a motor fault and shutdown
// even when no scan comes. Lock events are logged and counted.
class FollowingRunner final : public rpc::FollowingControlInterface {
 public:
  // `listener` (may be null, not owned) hears every lock update and every
  // setpoint sent. `robot` places the LiDAR on the base.
  FollowingRunner(const v1::FollowingConfig& config, const v1::RobotConfig& robot,
                  std::unique_ptr<motors::MotorInterface> motors,
                  const Clock* clock, metrics::Registry* metrics, ComponentRegistry* components,
                  following::FollowingListener* listener = nullptr);
  ~FollowingRunner() override;  // Stop()

  void Start();
  // Zero to the motors, then the loop ends. Idempotent.
  void Stop();

  // From the scan thread, after the pipeline; `scan_sequence` numbers the
  // scans the daemon processed (the API's scan_sequence).
  void OnScan(const drivers::AnnotatedFrame& frame, const PipelineOutput& out, uint64_t scan_sequence);

  // Control (any thread). Locks act on the latest scan's people: NOT_FOUND
  // when the track is not a confirmed person there.
  absl::Status LockTrack(uint64_t track_id) override;
  absl::Status LockNearest() override;
  void Release() override;
  void SetEnabled(bool on) override;
  // Latched zero to the wheels; the controller restarts from rest after.
  void SetEmergencyStop(bool on, const std::string& reason) override;

  following::LockSnapshot Snapshot() const override;
  following::VelocitySetpoint LastSent() const;

  // One part of the heartbeat line.
  std::string Summary() const;
  // The LiDAR's pose in the odometry frame from wheel odometry (motors with
  // encoders: the base's pose, then the mounting pose), for sources that
  // have no odometry of their own; nullopt otherwise.
  std::optional<tracking::SensorPose> OdometryPose() const;

 private:
  void Loop();
  // Logs and counts `events`, records them in the snapshot; then tells the
  // listener (outside the lock).
  void Report(const std::vector<following::LockEvent>& events) ABSL_LOCKS_EXCLUDED(mu_);
  void RecordEventsLocked(const std::vector<following::LockEvent>& events)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void UpdateHoldLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  bool LoopShouldWake() const ABSL_SHARED_LOCKS_REQUIRED(mu_) { return stop_ || loop_wake_; }
  void SetDriverFaultLocked(const absl::Status& why) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // After a successful command: clears a fault once the motors have been
  // healthy for a while.
  void NoteMotorsHealthyLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const Clock* clock_;
  const Rigid2 sensor_on_base_;
  const std::unique_ptr<motors::MotorInterface> motors_;
  ComponentRegistry* components_;
  mutable legd::Mutex mu_;
  following::Follower follower_ ABSL_GUARDED_BY(mu_);
  following::SetpointGuard guard_ ABSL_GUARDED_BY(mu_);
  following::LockSnapshot snapshot_ ABSL_GUARDED_BY(mu_);
  following::VelocitySetpoint sent_ ABSL_GUARDED_BY(mu_);
  bool driver_fault_ ABSL_GUARDED_BY(mu_) = false;
  std::optional<absl::Time> healthy_since_ ABSL_GUARDED_BY(mu_);
  following::FollowingListener* const listener_;
  motors::DiffDriveOdometry odometry_ ABSL_GUARDED_BY(mu_);
  bool odometry_valid_ ABSL_GUARDED_BY(mu_) = false;
  bool has_encoders_ = true;  // motion loop thread only
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  bool loop_wake_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;

  metrics::Gauge* lock_state_;
  metrics::Gauge* linear_;
  metrics::Gauge* angular_;
  metrics::Gauge* left_;
  metrics::Gauge* right_;
  metrics::Family<metrics::Counter>* events_;
  metrics::Counter* motor_faults_;
  metrics::Gauge* motor_fault_;
  metrics::Gauge* setpoint_age_;
  metrics::Histogram* follow_latency_;
};

}  // namespace legd
