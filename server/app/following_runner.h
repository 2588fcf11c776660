#pragma once

#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "absl/synchronization/mutex.h"
#include "drivers/bag/annotated_bag.h"
#include "drivers/motors/diff_drive_odometry.h"
#include "drivers/motors/motor_interface.h"
#include "legd/v1/config.pb.h"
#include "server/common/clock.h"
#include "server/daemon/component_registry.h"
#include "server/following/follower.h"
#include "server/following/setpoint_guard.h"
#include "server/metrics/metrics.h"
#include "server/pipeline/perception_pipeline.h"

namespace legd {

// Following in the daemon: on the scan thread, the lock and the controller
// turn each scan's people into a setpoint; on its own thread, the motion
// loop sends the guarded setpoint to the motors at 100 Hz, so the wheels
// stop on stale scans, a lost target, e-stop, a motor fault and shutdown
// even when no scan comes. Lock events are logged and counted.
class FollowingRunner {
 public:
  FollowingRunner(const v1::FollowingConfig& config, std::unique_ptr<motors::MotorInterface> motors,
                  const Clock* clock, metrics::Registry* metrics, ComponentRegistry* components);
  ~FollowingRunner();  // Stop()

  void Start();
  // Zero to the motors, then the loop ends. Idempotent.
  void Stop();

  // From the scan thread, after the pipeline.
  void OnScan(const drivers::AnnotatedFrame& frame, const PipelineOutput& out);

  // Control (any thread).
  void SetEnabled(bool on);
  void RequestLockNearest();
  void SetEmergencyStop(bool on);

  // One part of the heartbeat line.
  std::string Summary() const;
  // The robot's pose from wheel odometry (motors with encoders), for
  // sources that have no odometry of their own; nullopt otherwise.
  std::optional<tracking::SensorPose> OdometryPose() const;

 private:
  void Loop();

  const Clock* clock_;
  const std::unique_ptr<motors::MotorInterface> motors_;
  ComponentRegistry* components_;
  mutable absl::Mutex mu_;
  following::Follower follower_ ABSL_GUARDED_BY(mu_);
  following::SetpointGuard guard_ ABSL_GUARDED_BY(mu_);
  following::LockStatus lock_ ABSL_GUARDED_BY(mu_);
  following::VelocitySetpoint sent_ ABSL_GUARDED_BY(mu_);
  motors::DiffDriveOdometry odometry_ ABSL_GUARDED_BY(mu_);
  bool odometry_valid_ ABSL_GUARDED_BY(mu_) = false;
  bool has_encoders_ = true;  // motion loop thread only
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;

  metrics::Gauge* lock_state_;
  metrics::Gauge* linear_;
  metrics::Gauge* angular_;
  metrics::Gauge* left_;
  metrics::Gauge* right_;
  metrics::Family<metrics::Counter>* events_;
  metrics::Counter* motor_faults_;
};

}  // namespace legd
