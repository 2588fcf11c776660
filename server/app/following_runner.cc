#include "server/app/following_runner.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/common/logging.h"

namespace legd {
namespace {

constexpr absl::Duration kLoopPeriod = absl::Milliseconds(10);

}  // namespace

FollowingRunner::FollowingRunner(const v1::FollowingConfig& config,
                                 std::unique_ptr<motors::MotorInterface> motors, const Clock* clock,
                                 metrics::Registry* m, ComponentRegistry* components)
    : clock_(clock),
      motors_(std::move(motors)),
      components_(components),
      follower_(config),
      guard_(config.controller().setpoint_timeout_scan_periods()),
      odometry_(config.controller().track_width_m()),
      lock_state_(m->NewGaugeFamily("legd_lock_state",
                                    "Target lock: 0 UNLOCKED, 1 LOCKED, 2 OCCLUDED, 3 LOST")->Add({})),
      linear_(m->NewGaugeFamily("legd_setpoint_linear_mps", "Commanded linear speed, m/s")->Add({})),
      angular_(m->NewGaugeFamily("legd_setpoint_angular_radps", "Commanded turn rate, rad/s")->Add({})),
      left_(m->NewGaugeFamily("legd_setpoint_wheel_mps", "Commanded wheel speeds, m/s")->Add({{"wheel", "left"}})),
      right_(m->NewGaugeFamily("legd_setpoint_wheel_mps", "Commanded wheel speeds, m/s")->Add({{"wheel", "right"}})),
      events_(m->NewCounterFamily("legd_lock_events_total", "Target lock events by kind")),
      motor_faults_(m->NewCounterFamily("legd_motor_faults_total", "Motor commands that failed")->Add({})) {
  components_->Set("motors", v1::COMPONENT_STATE_STARTING, motors_->Describe());
}

FollowingRunner::~FollowingRunner() { Stop(); }

void FollowingRunner::Start() {
  components_->Set("motors", v1::COMPONENT_STATE_RUNNING, motors_->Describe());
  thread_ = std::thread([this] { Loop(); });
}

void FollowingRunner::Stop() {
  {
    absl::MutexLock l(&mu_);
    guard_.Shutdown();
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

void FollowingRunner::Loop() {
  for (int tick = 0;; ++tick) {
    following::VelocitySetpoint cmd;
    bool stopping;
    {
      absl::MutexLock l(&mu_);
      cmd = guard_.Command(clock_->Now());
      stopping = stop_;
    }
    // Outside the lock: a serial write may take a few milliseconds.
    const absl::Status s = motors_->SetWheelSpeeds(cmd.left_wheel_mps, cmd.right_wheel_mps);
    {
      absl::MutexLock l(&mu_);
      sent_ = cmd;
      if (!s.ok()) {
        guard_.SetDriverFault(true);
        motor_faults_->Increment();
        components_->Set("motors", v1::COMPONENT_STATE_FAILED, std::string(s.message()));
      }
    }
    linear_->Set(cmd.linear_mps);
    angular_->Set(cmd.angular_radps);
    left_->Set(cmd.left_wheel_mps);
    right_->Set(cmd.right_wheel_mps);
    // The zero of shutdown has been sent: done.
    if (stopping) return;
    // Wheel odometry at 20 Hz where there are encoders.
    if (has_encoders_ && s.ok() && tick % 5 == 0) {
      auto travel = motors_->ReadWheelTravel();
      absl::MutexLock l(&mu_);
      if (travel.ok()) {
        odometry_.Update(travel->left_m, travel->right_m);
        odometry_valid_ = true;
      } else if (travel.status().code() == absl::StatusCode::kUnimplemented) {
        has_encoders_ = false;
      } else {
        guard_.SetDriverFault(true);
        motor_faults_->Increment();
        components_->Set("motors", v1::COMPONENT_STATE_FAILED, std::string(travel.status().message()));
      }
    }
    absl::MutexLock l(&mu_);
    mu_.AwaitWithTimeout(absl::Condition(&stop_), kLoopPeriod);
  }
}

void FollowingRunner::OnScan(const drivers::AnnotatedFrame& f, const PipelineOutput& out) {
  const double yaw = f.sensor_pose ? f.sensor_pose->yaw : 0.0;
  // Setpoints age from the scan's last beam: a scan is only complete, and
  // its setpoint known, a scan period after its first beam.
  const absl::Time done =
      f.scan.acquisition_time +
      absl::Seconds(f.scan.beam_time_offset_s.empty() ? 0.0 : f.scan.beam_time_offset_s.back());
  following::Follower::Output o;
  {
    absl::MutexLock l(&mu_);
    o = follower_.Step(done, out.people, f.scan, yaw);
    guard_.Offer(o.setpoint);
    lock_ = o.lock;
  }
  lock_state_->Set(static_cast<double>(o.lock.state));
  auto log = GetLogger("following");
  for (const auto& e : o.events) {
    events_->Add({{"kind", following::LockEventName(e.kind)}})->Increment();
    if (e.kind == following::LockEvent::Kind::kReacquired) {
      log->warn("target {} track {} (was track {}): {}", following::LockEventName(e.kind), e.track_id,
                e.previous_track_id, e.reason);
    } else {
      log->info("target {} track {}: {}", following::LockEventName(e.kind), e.track_id, e.reason);
    }
  }
}

void FollowingRunner::SetEnabled(bool on) {
  absl::MutexLock l(&mu_);
  follower_.SetEnabled(on);
}

void FollowingRunner::RequestLockNearest() {
  absl::MutexLock l(&mu_);
  follower_.RequestLockNearest();
}

void FollowingRunner::SetEmergencyStop(bool on) {
  absl::MutexLock l(&mu_);
  guard_.SetEmergencyStop(on);
}

std::optional<tracking::SensorPose> FollowingRunner::OdometryPose() const {
  absl::MutexLock l(&mu_);
  if (!odometry_valid_) return std::nullopt;
  return tracking::SensorPose{odometry_.x(), odometry_.y(), odometry_.yaw()};
}

std::string FollowingRunner::Summary() const {
  absl::MutexLock l(&mu_);
  std::string s = absl::StrCat("lock ", following::LockStateName(lock_.state));
  if (lock_.state == following::LockState::kLocked) {
    absl::StrAppend(&s, absl::StrFormat(" #%d at %.2f m", lock_.track_id, lock_.range_m));
  }
  absl::StrAppend(&s, absl::StrFormat(" | v %.2f m/s w %.2f rad/s (%s)", sent_.linear_mps, sent_.angular_radps,
                                      following::LimitReasonName(sent_.limit_reason)));
  return s;
}

}  // namespace legd
