#include "server/app/following_runner.h"

#include <algorithm>
#include <chrono>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "server/common/logging.h"
#include "server/rpc/frame_transform.h"

namespace legd {
namespace {

constexpr absl::Duration kLoopPeriod = absl::Milliseconds(10);
// A motor fault clears once every command and read has succeeded for this
// long: the device is back (E-stop released, cable replugged), not merely
// answering one packet in between errors. Motion then restarts from rest.
constexpr absl::Duration kFaultClearAfter = absl::Milliseconds(500);

}  // namespace

FollowingRunner::FollowingRunner(const v1::FollowingConfig& config, const v1::RobotConfig& robot,
                                 std::unique_ptr<motors::MotorInterface> motors, const Clock* clock,
                                 metrics::Registry* m, ComponentRegistry* components,
                                 following::FollowingListener* listener)
    : clock_(clock),
      sensor_on_base_(rpc::FrameTransform::SensorOnBase(robot)),
      motors_(std::move(motors)),
      components_(components),
      follower_(config, sensor_on_base_),
      guard_(config.controller().setpoint_timeout_scan_periods()),
      listener_(listener),
      odometry_(config.controller().track_width_m()),
      lock_state_(m->NewGaugeFamily("legd_lock_state",
                                    "Target lock: 0 UNLOCKED, 1 LOCKED, 2 OCCLUDED, 3 LOST")->Add({})),
      linear_(m->NewGaugeFamily("legd_setpoint_linear_mps", "Commanded linear speed, m/s")->Add({})),
      angular_(m->NewGaugeFamily("legd_setpoint_angular_radps", "Commanded turn rate, rad/s")->Add({})),
      left_(m->NewGaugeFamily("legd_setpoint_wheel_mps", "Commanded wheel speeds, m/s")->Add({{"wheel", "left"}})),
      right_(m->NewGaugeFamily("legd_setpoint_wheel_mps", "Commanded wheel speeds, m/s")->Add({{"wheel", "right"}})),
      events_(m->NewCounterFamily("legd_lock_events_total", "Target lock events by kind")),
      motor_faults_(m->NewCounterFamily("legd_motor_faults_total", "Motor commands that failed")->Add({})),
      motor_fault_(m->NewGaugeFamily("legd_motor_fault",
                                     "1 while a motor fault holds the wheels at zero, else 0")->Add({})),
      setpoint_age_(m->NewGaugeFamily("legd_setpoint_age_seconds",
                                      "Age of the latest scan's setpoint when the motor loop last ran")
                        ->Add({})),
      follow_latency_(m->NewHistogramFamily("legd_stage_latency_seconds",
                                            "Wall-clock time of each per-scan stage",
                                            metrics::kStageLatencyBuckets)
                          ->Add({{"stage", "follow"}})) {
  components_->Set("motors", v1::COMPONENT_STATE_STARTING, motors_->Describe());
}

FollowingRunner::~FollowingRunner() { Stop(); }

void FollowingRunner::Start() {
  components_->Set("motors", v1::COMPONENT_STATE_RUNNING, motors_->Describe());
  thread_ = std::thread([this] { Loop(); });
}

void FollowingRunner::Stop() {
  {
    legd::MutexLock l(&mu_);
    guard_.Shutdown();
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

namespace {

// Whether `a` and `b` are the same command for clients: the loop's zeros
// carry the loop's time, which changes every tick.
bool SameCommand(const following::VelocitySetpoint& a, const following::VelocitySetpoint& b) {
  return a.scan_sequence == b.scan_sequence && a.limit_reason == b.limit_reason &&
         a.linear_mps == b.linear_mps && a.angular_radps == b.angular_radps &&
         a.left_wheel_mps == b.left_wheel_mps && a.right_wheel_mps == b.right_wheel_mps;
}

}  // namespace

void FollowingRunner::Loop() {
  std::optional<following::VelocitySetpoint> published;
  for (int tick = 0;; ++tick) {
    following::VelocitySetpoint cmd;
    bool stopping;
    {
      legd::MutexLock l(&mu_);
      const absl::Time now = clock_->Now();
      cmd = guard_.Command(now);
      stopping = stop_;
      if (auto t = guard_.latest_time()) setpoint_age_->Set(absl::ToDoubleSeconds(now - *t));
    }
    // Outside the lock: a serial write may take a few milliseconds.
    const absl::Status s = motors_->SetWheelSpeeds(cmd.left_wheel_mps, cmd.right_wheel_mps);
    {
      legd::MutexLock l(&mu_);
      sent_ = cmd;
      if (!s.ok()) {
        SetDriverFaultLocked(s);
      } else {
        NoteMotorsHealthyLocked();
      }
    }
    if (listener_ != nullptr && (!published || !SameCommand(*published, cmd))) {
      listener_->OnSetpoint(cmd);
      published = cmd;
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
      legd::MutexLock l(&mu_);
      if (travel.ok()) {
        odometry_.Update(travel->left_m, travel->right_m);
        odometry_valid_ = true;
      } else if (travel.status().code() == absl::StatusCode::kUnimplemented) {
        has_encoders_ = false;
      } else {
        SetDriverFaultLocked(travel.status());
      }
    }
    legd::MutexLock l(&mu_);
    // The next tick, or sooner when the setpoint just sent goes stale: the
    // zero then leaves at once, not up to a period later.
    absl::Duration wait = kLoopPeriod;
    const absl::Time now = clock_->Now();
    if (auto stale = guard_.stale_at(); stale && *stale > now) {
      wait = std::min(wait, *stale - now + absl::Microseconds(100));
    }
    mu_.AwaitWithTimeout(absl::Condition(this, &FollowingRunner::LoopShouldWake), wait);
    loop_wake_ = false;
  }
}

void FollowingRunner::SetDriverFaultLocked(const absl::Status& why) {
  healthy_since_.reset();
  motor_faults_->Increment();
  if (!driver_fault_) GetLogger("following")->error("motor fault, wheels stopped: {}", std::string(why.message()));
  guard_.SetDriverFault(true);
  driver_fault_ = true;
  motor_fault_->Set(1);
  UpdateHoldLocked();
  components_->Set("motors", v1::COMPONENT_STATE_FAILED, std::string(why.message()));
}

void FollowingRunner::NoteMotorsHealthyLocked() {
  if (!driver_fault_) return;
  const absl::Time now = clock_->Now();
  if (!healthy_since_) healthy_since_ = now;
  if (now - *healthy_since_ < kFaultClearAfter) return;
  healthy_since_.reset();
  guard_.SetDriverFault(false);
  driver_fault_ = false;
  motor_fault_->Set(0);
  UpdateHoldLocked();
  components_->Set("motors", v1::COMPONENT_STATE_RUNNING, motors_->Describe());
  GetLogger("following")->info("motors answer again for {}: fault cleared",
                               absl::FormatDuration(kFaultClearAfter));
}

void FollowingRunner::UpdateHoldLocked() {
  if (guard_.emergency_stop()) {
    follower_.Hold(following::LimitReason::kEmergencyStop);
  } else if (driver_fault_) {
    follower_.Hold(following::LimitReason::kDriverFault);
  } else {
    follower_.Hold(std::nullopt);
  }
}

void FollowingRunner::OnScan(const drivers::AnnotatedFrame& f, const PipelineOutput& out,
                             uint64_t scan_sequence) {
  const double yaw = f.sensor_pose ? f.sensor_pose->yaw : 0.0;
  // Setpoints age from the scan's last beam: a scan is only complete, and
  // its setpoint known, a scan period after its first beam.
  const absl::Time done =
      f.scan.acquisition_time +
      absl::Seconds(f.scan.beam_time_offset_s.empty() ? 0.0 : f.scan.beam_time_offset_s.back());
  following::Follower::Output o;
  const auto start = std::chrono::steady_clock::now();
  {
    legd::MutexLock l(&mu_);
    o = follower_.Step(done, out.people, f.scan, yaw);
    o.setpoint.scan_sequence = scan_sequence;
    guard_.Offer(o.setpoint);
    snapshot_.scan_sequence = scan_sequence;
    snapshot_.scan_acquisition_time = f.scan.acquisition_time;
    snapshot_.sensor_pose = f.sensor_pose;
  }
  follow_latency_->Observe(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  lock_state_->Set(static_cast<double>(o.lock.state));
  Report(o.events);
}

void FollowingRunner::RecordEventsLocked(const std::vector<following::LockEvent>& events) {
  snapshot_.lock = follower_.lock();
  snapshot_.following_enabled = follower_.enabled();
  snapshot_.emergency_stop = guard_.emergency_stop();
  auto log = GetLogger("following");
  for (const auto& e : events) {
    events_->Add({{"kind", following::LockEventName(e.kind)}})->Increment();
    if (e.kind == following::LockEvent::Kind::kReacquired) {
      log->warn("target {} track {} (was track {}): {}", following::LockEventName(e.kind), e.track_id,
                e.previous_track_id, e.reason);
    } else {
      log->info("target {} track {}: {}", following::LockEventName(e.kind), e.track_id, e.reason);
    }
    snapshot_.last_event = e;
    snapshot_.last_event_time = clock_->Now();
    ++snapshot_.event_count;
  }
}

void FollowingRunner::Report(const std::vector<following::LockEvent>& events) {
  following::LockSnapshot snap;
  {
    legd::MutexLock l(&mu_);
    RecordEventsLocked(events);
    snap = snapshot_;
  }
  if (listener_ != nullptr) listener_->OnTargetLock(snap);
}

absl::Status FollowingRunner::LockTrack(uint64_t track_id) {
  std::vector<following::LockEvent> events;
  absl::Status s;
  {
    legd::MutexLock l(&mu_);
    s = follower_.Lock(track_id, &events);
  }
  if (s.ok()) Report(events);
  return s;
}

absl::Status FollowingRunner::LockNearest() {
  std::vector<following::LockEvent> events;
  absl::Status s;
  {
    legd::MutexLock l(&mu_);
    s = follower_.LockNearest(&events);
  }
  if (s.ok()) Report(events);
  return s;
}

void FollowingRunner::Release() {
  std::vector<following::LockEvent> events;
  {
    legd::MutexLock l(&mu_);
    follower_.Release(&events);
  }
  Report(events);
}

void FollowingRunner::SetEnabled(bool on) {
  {
    legd::MutexLock l(&mu_);
    follower_.SetEnabled(on);
  }
  GetLogger("following")->info("following {}", on ? "enabled" : "disabled");
  Report({});
}

void FollowingRunner::SetEmergencyStop(bool on, const std::string& reason) {
  {
    legd::MutexLock l(&mu_);
    guard_.SetEmergencyStop(on);
    UpdateHoldLocked();
    // Wake the motor loop so the zero goes out now, not at its next tick.
    loop_wake_ = true;
  }
  auto log = GetLogger("following");
  if (on) {
    log->warn("EMERGENCY STOP: {}", reason.empty() ? "requested" : reason);
  } else {
    log->warn("emergency stop cleared");
  }
  Report({});
}

following::LockSnapshot FollowingRunner::Snapshot() const {
  legd::MutexLock l(&mu_);
  following::LockSnapshot s = snapshot_;
  s.lock = follower_.lock();
  s.following_enabled = follower_.enabled();
  s.emergency_stop = guard_.emergency_stop();
  return s;
}

following::VelocitySetpoint FollowingRunner::LastSent() const {
  legd::MutexLock l(&mu_);
  return sent_;
}

std::optional<tracking::SensorPose> FollowingRunner::OdometryPose() const {
  legd::MutexLock l(&mu_);
  if (!odometry_valid_) return std::nullopt;
  const Rigid2 sensor = Rigid2{odometry_.x(), odometry_.y(), odometry_.yaw()} * sensor_on_base_;
  return tracking::SensorPose{sensor.x, sensor.y, sensor.yaw};
}

std::string FollowingRunner::Summary() const {
  legd::MutexLock l(&mu_);
  const following::LockStatus& lock = follower_.lock();
  std::string s = absl::StrCat("lock ", following::LockStateName(lock.state));
  if (lock.state == following::LockState::kLocked) {
    absl::StrAppend(&s, absl::StrFormat(" #%d at %.2f m", lock.track_id, lock.range_m));
  }
  absl::StrAppend(&s, absl::StrFormat(" | v %.2f m/s w %.2f rad/s (%s)", sent_.linear_mps, sent_.angular_radps,
                                      following::LimitReasonName(sent_.limit_reason)));
  return s;
}

}  // namespace legd
