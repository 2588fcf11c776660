#include "server/app/following_runner.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/realtime_priority.h"
#include "server/common/logging.h"
#include "server/rpc/frame_transform.h"

namespace legd::app {
namespace {

// legd_lock_state's `state` values: the LockState names in lower case.
std::vector<std::string> LockStateLabels() {
  std::vector<std::string> names;
  for (auto st : {following::LockState::kUnlocked, following::LockState::kLocked,
                  following::LockState::kOccluded, following::LockState::kLost,
                  following::LockState::kSearching}) {
    names.push_back(absl::AsciiStrToLower(following::LockStateName(st)));
  }
  return names;
}

std::vector<bool> WatchesStopZone(const std::vector<FollowingRunner::Lidar>& lidars) {
  std::vector<bool> w;
  for (const auto& l : lidars) w.push_back(l.watches_stop_zone);
  return w;
}

constexpr absl::Duration kLoopPeriod = absl::Milliseconds(10);
// A scan's new setpoint is written at once, but no sooner than this after
// the previous write began: however fast scans come (several LiDARs, a
// client feeding PublishScans), the motors get at most one write per gap
// from them besides the grid's.
constexpr absl::Duration kMinSetpointGap = absl::Milliseconds(2);
// SCHED_FIFO priority of the motion loop: above ordinary threads, below
// the kernel's own interrupt threads (50) and watchdogs (99).
constexpr int kMotionPriority = 40;
// A motor fault clears once every command and read has succeeded for this
// long: the device is back (E-stop released, cable replugged), not merely
// answering one packet in between errors. Motion then restarts from rest.
constexpr absl::Duration kFaultClearAfter = absl::Milliseconds(500);
// How long an e-stop waits for the motion loop to write its zero: a
// RoboClaw write with its retries and deadlines takes well under this; a
// loop that takes longer is reported, not waited for.
constexpr absl::Duration kStopAnswerTimeout = absl::Seconds(1);
// Motion-loop periods and e-stop-to-zero times: 1 ms to 1 s.
const std::vector<double> kMotionBuckets = {1e-3,    2.5e-3, 5e-3,   9e-3,   9.5e-3, 1e-2,
                                            1.05e-2, 1.1e-2, 1.2e-2, 1.5e-2, 2e-2,   3e-2,
                                            5e-2,    0.1,    0.25,   1};

// Whether `a` and `b` are the same command for clients: the loop's zeros
// carry the loop's time, which changes every tick.
bool SameCommand(const following::VelocitySetpoint& a, const following::VelocitySetpoint& b) {
  return a.scan_sequence == b.scan_sequence && a.limit_reason == b.limit_reason &&
         a.linear_mps == b.linear_mps && a.angular_radps == b.angular_radps &&
         a.left_wheel_mps == b.left_wheel_mps && a.right_wheel_mps == b.right_wheel_mps;
}

bool IsZero(const following::VelocitySetpoint& s) {
  return s.left_wheel_mps == 0 && s.right_wheel_mps == 0;
}

}  // namespace

FollowingRunner::FollowingRunner(const v1::FollowingConfig& config, const v1::RobotConfig& robot,
                                 std::unique_ptr<motors::MotorInterface> motors, const Clock* clock,
                                 metrics::Registry* m, daemon::ComponentRegistry* components,
                                 following::FollowingListener* listener, std::vector<Lidar> lidars)
    : clock_(clock),
      follow_time_(*clock),
      sensor_on_base_(rpc::FrameTransform::SensorOnBase(robot)),
      motors_(std::move(motors)),
      components_(components),
      listener_(listener),
      follower_(config, sensor_on_base_),
      lidars_(lidars.empty() ? std::vector<Lidar>{Lidar{sensor_on_base_, true}}
                             : std::move(lidars)),
      latest_scans_(lidars_.size()),
      guard_(config.controller().setpoint_timeout_scan_periods(), WatchesStopZone(lidars_)),
      odometry_(config.controller().track_width_m()),
      lock_state_(m->NewGaugeFamily(
                      "legd_lock_state",
                      "1 for the target lock's current state (unlocked, locked, occluded, lost, "
                      "searching), 0 for the others"),
                  {}, LockStateLabels()),
      emergency_stop_(
          m->NewGaugeFamily("legd_emergency_stop", "1 while an emergency stop is latched, else 0")
              ->Add({})),
      following_enabled_(
          m->NewGaugeFamily(
               "legd_following_enabled",
               "1 while following may drive the wheels (Following.SetFollowing), else 0")
              ->Add({})),
      linear_(m->NewGaugeFamily("legd_setpoint_linear_meters_per_second", "Commanded linear speed")
                  ->Add({})),
      angular_(m->NewGaugeFamily("legd_setpoint_angular_radians_per_second", "Commanded turn rate")
                   ->Add({})),
      left_(m->NewGaugeFamily("legd_setpoint_wheel_meters_per_second",
                              "Commanded wheel surface speeds")
                ->Add({{"wheel", "left"}})),
      right_(m->NewGaugeFamily("legd_setpoint_wheel_meters_per_second",
                               "Commanded wheel surface speeds")
                 ->Add({{"wheel", "right"}})),
      events_(m->NewCounterFamily("legd_lock_events_total", "Target lock events by kind")),
      motor_faults_(
          m->NewCounterFamily("legd_motor_faults_total", "Motor commands that failed")->Add({})),
      motor_fault_(m->NewGaugeFamily("legd_motor_fault",
                                     "1 while a motor fault holds the wheels at zero, else 0")
                       ->Add({})),
      setpoint_age_(
          m->NewGaugeFamily("legd_setpoint_age_seconds",
                            "Time since the latest scan arrived when the motor loop last ran "
                            "(host monotonic clock)")
              ->Add({})),
      follow_latency_(m->NewHistogramFamily("legd_stage_latency_seconds",
                                            "Wall-clock time of each per-scan stage",
                                            metrics::kStageLatencyBuckets)
                          ->Add({{"stage", "follow"}})),
      loop_period_(m->NewHistogramFamily("legd_motion_loop_period_seconds",
                                         "Time between the starts of consecutive motion-loop ticks "
                                         "(10 ms on the grid, less when a scan brings a setpoint)",
                                         kMotionBuckets)
                       ->Add({})),
      stop_latency_(m->NewHistogramFamily(
                         "legd_emergency_stop_seconds",
                         "From an e-stop request to its zero written to the motors", kMotionBuckets)
                        ->Add({})) {
  {
    legd::MutexLock l(&follow_mu_);
    SetLockStateLocked(follower_.lock().state);
    following_enabled_->Set(follower_.enabled() ? 1 : 0);
  }
  emergency_stop_->Set(0);
  if (listener_ != nullptr) {
    relay_.emplace(
        [listener = listener_](following::VelocitySetpoint& sent) { listener->OnSetpoint(sent); });
  }
  components_->Set("motors", v1::COMPONENT_STATE_STARTING, motors_->Describe());
}

FollowingRunner::~FollowingRunner() { Stop(); }

void FollowingRunner::Start(std::function<void(MonoTime)> alive) {
  alive_ = std::move(alive);
  components_->Set("motors", v1::COMPONENT_STATE_RUNNING, motors_->Describe());
  // A command decided fresh goes stale while a driver retries it or reads
  // after it: the driver asks again before each try.
  motors_->SetMotionGate([this] { return MotionLeft(); });
  thread_ = std::thread([this] { Loop(); });
}

void FollowingRunner::Stop() {
  {
    legd::MutexLock l(&motion_mu_);
    guard_.Shutdown();
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
  {
    // A loop never started answers waiting e-stops too.
    legd::MutexLock l(&motion_mu_);
    loop_done_ = true;
  }
  // The shutdown's zero, the last setpoint, reaches the subscribers, and
  // the last reports their readers.
  if (relay_) relay_->Stop();
  reports_.Stop();
}

void FollowingRunner::Loop() {
  // Ahead of ordinary threads where the daemon may (CAP_SYS_NICE): the
  // wheels' commands must not queue behind stream clients.
  const absl::Status realtime = RaiseThreadToRealtime(kMotionPriority);
  reports_.Push([realtime] {
    if (realtime.ok()) {
      common::GetLogger("following")
          ->info("motion loop at real-time priority (SCHED_FIFO {})", kMotionPriority);
    } else {
      common::GetLogger("following")
          ->info("motion loop at normal priority: {}", std::string(realtime.message()));
    }
  });
  std::optional<following::VelocitySetpoint> published;
  std::optional<MonoTime> last_start;
  MonoTime next_tick = clock_->Monotonic();
  for (int tick = 0;; ++tick) {
    const MonoTime start = clock_->Monotonic();
    if (last_start) loop_period_->Observe(absl::ToDoubleSeconds(start - *last_start));
    last_start = start;
    bool took_setpoint = false;
    if (!Tick(tick, &published, &took_setpoint)) break;
    if (alive_) alive_(clock_->Monotonic());
    legd::MutexLock l(&motion_mu_);
    // The next tick on a fixed 100 Hz grid (the tick's own work does not
    // stretch the period; after a tick late by a whole period the grid
    // starts again from now), or sooner when the setpoint just sent goes
    // stale, an e-stop wakes the loop (the zero then leaves at once, not up
    // to a period later) or a scan brings a new setpoint. A tick that took a
    // new setpoint restarts the grid from its start; other early ticks leave
    // it where it is.
    const MonoTime now = clock_->Monotonic();
    if (took_setpoint) {
      next_tick = start + kLoopPeriod;
    } else if (now >= next_tick) {
      next_tick += kLoopPeriod;
    }
    if (next_tick <= now) next_tick = now + kLoopPeriod;
    MonoTime deadline = next_tick;
    // Motion sent on a setpoint that went stale during the tick (its write
    // or the read after it took that long): the zero goes now.
    if (auto stale = guard_.stale_at(); stale && (*stale > now || !IsZero(sent_))) {
      deadline = std::min(deadline, std::max(now, *stale + absl::Microseconds(100)));
    }
    // Within the gap after this tick only a stop or an e-stop wakes it.
    if (const MonoTime gap_end = std::min(start + kMinSetpointGap, deadline); now < gap_end) {
      motion_mu_.AwaitWithTimeout(absl::Condition(this, &FollowingRunner::StopWakes),
                                  gap_end - now);
    }
    if (!StopWakes()) {
      const MonoTime later = clock_->Monotonic();
      if (later < deadline) {
        motion_mu_.AwaitWithTimeout(absl::Condition(this, &FollowingRunner::LoopShouldWake),
                                    deadline - later);
      }
    }
    loop_wake_ = false;
  }
  legd::MutexLock l(&motion_mu_);
  loop_done_ = true;
}

bool FollowingRunner::Tick(int tick, std::optional<following::VelocitySetpoint>* published,
                           bool* took_setpoint) {
  following::VelocitySetpoint cmd;
  bool stopping;
  uint64_t stops_before_command;
  {
    legd::MutexLock l(&motion_mu_);
    const MonoTime now = clock_->Monotonic();
    cmd = guard_.Command(now, clock_->Now());
    // This command holds every setpoint offered so far.
    *took_setpoint = setpoint_wake_;
    setpoint_wake_ = false;
    // After a command the driver abandoned, a zero first: the driver takes
    // no motion until one is written, even if the stop was cleared since.
    if (zero_next_) {
      cmd.linear_mps = cmd.angular_radps = cmd.left_wheel_mps = cmd.right_wheel_mps = 0;
      if (cmd.limit_reason == following::LimitReason::kNone)
        cmd.limit_reason = following::LimitReason::kEmergencyStop;
    }
    // Every e-stop asked for by now is answered by this command's write.
    stops_before_command = stop_requests_;
    stopping = stop_;
    if (auto t = guard_.latest_arrival()) {
      setpoint_age_->Set(absl::ToDoubleSeconds(now - *t));
    } else if (guard_.any_arrival()) {
      // A LiDAR of the stop zone has delivered nothing yet: no data there at all.
      setpoint_age_->Set(std::numeric_limits<double>::infinity());
    }
  }
  // Outside the lock: a serial write may take a few milliseconds.
  const absl::Status s = motors_->SetWheelSpeeds(cmd.left_wheel_mps, cmd.right_wheel_mps);
  {
    legd::MutexLock l(&motion_mu_);
    last_write_ = s;
    const bool abandoned = s.code() == absl::StatusCode::kCancelled;
    // Given up at the gate as its data went stale (a try may have gone
    // out): not a fault.
    const bool gave_way = s.code() == absl::StatusCode::kAborted;
    if (abandoned) {
      // Abandoned for an emergency stop (MotorInterface::Preempt): not a
      // fault, and not sent; a zero follows at once.
      zero_next_ = true;
    } else if (gave_way) {
      // Shown as sent: an earlier try may be on the wire. Being motion, the
      // loop wakes for the zero at the stale time (or at once, past it).
      sent_ = cmd;
    } else if (!s.ok()) {
      sent_ = cmd;
      SetDriverFaultLocked(s);
      // The fault clears the setpoint, and with it the stale time the loop
      // would wake at: a motion command that may be on the wire gets its
      // zero now.
      if (!IsZero(cmd)) loop_wake_ = true;
    } else {
      sent_ = cmd;
      if (IsZero(cmd)) zero_next_ = false;
      NoteMotorsHealthyLocked();
    }
    // An abandoned command answers no stop: the zero after it does.
    if (stops_before_command > stops_answered_ && !abandoned && !gave_way &&
        (IsZero(cmd) || !s.ok())) {
      stops_answered_ = stops_before_command;
      stop_result_ = s;
    }
  }
  // An abandoned command was never the wheels' setpoint: nothing to show,
  // and the zero goes out now, not at the next tick.
  if (s.code() == absl::StatusCode::kCancelled) {
    legd::MutexLock l(&motion_mu_);
    loop_wake_ = true;
    return true;
  }
  if (relay_ && (!*published || !SameCommand(**published, cmd))) {
    relay_->Push(cmd);
    *published = cmd;
  }
  linear_->Set(cmd.linear_mps);
  angular_->Set(cmd.angular_radps);
  left_->Set(cmd.left_wheel_mps);
  right_->Set(cmd.right_wheel_mps);
  // The zero of shutdown has been sent: done.
  if (stopping) return false;
  // Wheel odometry at 20 Hz where there are encoders.
  if (has_encoders_ && s.ok() && tick % 5 == 0) ReadOdometry();
  return true;
}

absl::Duration FollowingRunner::MotionLeft() {
  legd::MutexLock l(&motion_mu_);
  const MonoTime now = clock_->Monotonic();
  if (stop_ || StopPendingLocked() || IsZero(guard_.Command(now, clock_->Now())))
    return absl::ZeroDuration();
  const std::optional<MonoTime> stale = guard_.stale_at();
  return stale ? *stale - now : absl::ZeroDuration();
}

void FollowingRunner::ReadOdometry() {
  {
    // A stop waiting for its zero goes first: the read is skipped.
    legd::MutexLock l(&motion_mu_);
    if (StopPendingLocked()) return;
  }
  auto travel = motors_->ReadWheelTravel();
  legd::MutexLock l(&motion_mu_);
  if (travel.ok()) {
    odometry_.Update(travel->left_m, travel->right_m);
    odometry_valid_ = true;
  } else if (travel.status().code() == absl::StatusCode::kUnimplemented) {
    has_encoders_ = false;
  } else if (travel.status().code() == absl::StatusCode::kAborted ||
             travel.status().code() == absl::StatusCode::kCancelled) {
    // Gave way to the zero of data going stale, or of a stop; read again later.
  } else {
    SetDriverFaultLocked(travel.status());
    if (!IsZero(sent_)) loop_wake_ = true;  // as after a failed write: the zero now
  }
}

void FollowingRunner::SetDriverFaultLocked(const absl::Status& why) {
  healthy_since_.reset();
  motor_faults_->Increment();
  // Logged and shown off this thread (the motion loop's): a log write or
  // the status registry's lock must not hold up the zero that follows.
  reports_.Push([this, first = !driver_fault_, detail = std::string(why.message())] {
    if (first) common::GetLogger("following")->error("motor fault, wheels stopped: {}", detail);
    components_->Set("motors", v1::COMPONENT_STATE_FAILED, detail);
  });
  guard_.SetDriverFault(true);
  driver_fault_ = true;
  motor_fault_->Set(1);
  UpdateHoldLocked();
}

void FollowingRunner::NoteMotorsHealthyLocked() {
  if (!driver_fault_) return;
  const MonoTime now = clock_->Monotonic();
  if (!healthy_since_) healthy_since_ = now;
  if (now - *healthy_since_ < kFaultClearAfter) return;
  healthy_since_.reset();
  guard_.SetDriverFault(false);
  driver_fault_ = false;
  motor_fault_->Set(0);
  UpdateHoldLocked();
  reports_.Push([this, describe = motors_->Describe()] {
    components_->Set("motors", v1::COMPONENT_STATE_RUNNING, describe);
    common::GetLogger("following")
        ->info("motors answer again for {}: fault cleared", absl::FormatDuration(kFaultClearAfter));
  });
}

void FollowingRunner::UpdateHoldLocked() {
  if (guard_.emergency_stop()) {
    hold_ = following::LimitReason::kEmergencyStop;
  } else if (driver_fault_) {
    hold_ = following::LimitReason::kDriverFault;
  } else {
    hold_.reset();
  }
}

void FollowingRunner::OnScan(const ScanFrame& f, const pipeline::PipelineOutput& out,
                             uint64_t scan_sequence, MonoTime arrived, size_t lidar) {
  if (lidar >= lidars_.size()) return;
  // Data ages from when it arrived on this host, and never from later.
  const MonoTime arrival = std::min(arrived, clock_->Monotonic());
  std::optional<following::LimitReason> hold;
  uint64_t epoch;
  {
    legd::MutexLock l(&motion_mu_);
    hold = hold_;
    epoch = guard_.epoch();
  }
  following::Follower::Output o;
  const auto start = std::chrono::steady_clock::now();
  {
    // The controller's step, outside the motion side's lock.
    legd::MutexLock l(&follow_mu_);
    // An e-stop or a fault set and cleared since the last step was never
    // seen as a hold: the controller still starts from rest.
    if (epoch != stepped_epoch_) follower_.RestartFromRest();
    stepped_epoch_ = epoch;
    follower_.Hold(hold);
    // Frames of several LiDARs may be stepped out of their arrivals' order
    // by a little: the lock and the controller never see time go back.
    const absl::Time t = std::max(follow_time_.At(arrival), last_step_time_);
    last_step_time_ = t;
    o = follower_.Step(t, out.people, f.scan, StopZoneLocked(f.scan, lidar), f.sensor_pose);
    o.setpoint.scan_sequence = scan_sequence;
    snapshot_.scan_sequence = scan_sequence;
    snapshot_.scan_acquisition_time = f.scan.acquisition_time;
    snapshot_.sensor_pose = f.sensor_pose;
    SetLockStateLocked(o.lock.state);
  }
  {
    legd::MutexLock l(&motion_mu_);
    // Refused when an e-stop or a fault came or went during the step.
    // A setpoint taken wakes the motion loop to send it now.
    if (guard_.Offer(o.setpoint, arrival, f.nominal_scan_period, epoch, lidar))
      setpoint_wake_ = true;
  }
  follow_latency_->Observe(
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  Report(o.events);
}

std::vector<following::MountedScan> FollowingRunner::StopZoneLocked(const LaserScan& scan,
                                                                    size_t lidar) {
  if (lidars_.size() == 1) return {following::MountedScan{&scan, lidars_[0].on_base}};
  latest_scans_[lidar] = scan;
  std::vector<following::MountedScan> zone;
  for (size_t k = 0; k < lidars_.size(); ++k) {
    if (lidars_[k].watches_stop_zone && latest_scans_[k])
      zone.push_back({&*latest_scans_[k], lidars_[k].on_base});
  }
  return zone;
}

void FollowingRunner::RecordEventsLocked(const std::vector<following::LockEvent>& events) {
  snapshot_.lock = follower_.lock();
  snapshot_.following_enabled = follower_.enabled();
  auto log = common::GetLogger("following");
  for (const auto& e : events) {
    events_->Add({{"kind", following::LockEventName(e.kind)}})->Increment();
    if (e.kind == following::LockEvent::Kind::kReacquired) {
      log->warn("target {} track {} (was track {}): {}", following::LockEventName(e.kind),
                e.track_id, e.previous_track_id, e.reason);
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
    legd::MutexLock l(&follow_mu_);
    RecordEventsLocked(events);
    snap = snapshot_;
  }
  {
    legd::MutexLock l(&motion_mu_);
    snap.emergency_stop = guard_.emergency_stop();
  }
  if (listener_ != nullptr) listener_->OnTargetLock(snap);
}

absl::Status FollowingRunner::LockTrack(uint64_t track_id) {
  std::vector<following::LockEvent> events;
  absl::Status s;
  {
    legd::MutexLock l(&follow_mu_);
    s = follower_.Lock(track_id, &events);
    SetLockStateLocked(follower_.lock().state);
  }
  if (s.ok()) Report(events);
  return s;
}

absl::Status FollowingRunner::LockNearest() {
  std::vector<following::LockEvent> events;
  absl::Status s;
  {
    legd::MutexLock l(&follow_mu_);
    s = follower_.LockNearest(&events);
    SetLockStateLocked(follower_.lock().state);
  }
  if (s.ok()) Report(events);
  return s;
}

void FollowingRunner::Release() {
  std::vector<following::LockEvent> events;
  {
    legd::MutexLock l(&follow_mu_);
    follower_.Release(&events);
    SetLockStateLocked(follower_.lock().state);
  }
  Report(events);
}

void FollowingRunner::SetLockStateLocked(following::LockState state) {
  // Called every scan: only a change is worth the label and the stores.
  if (state == shown_lock_state_) return;
  shown_lock_state_ = state;
  lock_state_.Set(absl::AsciiStrToLower(following::LockStateName(state)));
}

void FollowingRunner::SetEnabled(bool on) {
  {
    legd::MutexLock l(&follow_mu_);
    follower_.SetEnabled(on);
    following_enabled_->Set(on ? 1 : 0);
  }
  common::GetLogger("following")->info("following {}", on ? "enabled" : "disabled");
  Report({});
}

bool FollowingRunner::StopAnswered(StopWait* w) {
  return w->runner->stops_answered_ >= w->ticket || w->runner->loop_done_;
}

absl::Status FollowingRunner::StopResultLocked(uint64_t ticket) const {
  if (stops_answered_ >= ticket) {
    if (stop_result_.ok()) return absl::OkStatus();
    return absl::UnavailableError(absl::StrCat(
        "emergency stop set, but the motors did not take the zero: ", stop_result_.message()));
  }
  // The loop has ended: its last command was the shutdown's zero, if that
  // write succeeded; no write answers this stop itself.
  if (loop_done_ && IsZero(sent_) && last_write_.ok()) return absl::OkStatus();
  return absl::UnavailableError(
      absl::StrCat("emergency stop set, but the motion loop has ended",
                   last_write_.ok() ? "" : absl::StrCat(": ", last_write_.message())));
}

absl::Status FollowingRunner::SetEmergencyStop(bool on, const std::string& reason) {
  auto log = common::GetLogger("following");
  absl::Status result;
  const MonoTime asked = clock_->Monotonic();
  StopWait wait{this, 0};
  {
    legd::MutexLock l(&motion_mu_);
    guard_.SetEmergencyStop(on);
    emergency_stop_->Set(on ? 1 : 0);
    UpdateHoldLocked();
    // Wake the motor loop so the zero goes out now, not at its next tick.
    loop_wake_ = true;
    if (on) wait.ticket = ++stop_requests_;
  }
  if (on) {
    // A motion command the loop is writing now was computed before the
    // stop: the driver abandons it, so that it cannot reach the wire after
    // this returns, even when the port is slow to take it. Outside the
    // lock: the driver may take locks of its own, and the loop holds those
    // while it writes and then takes this one.
    motors_->Preempt();
    legd::MutexLock l(&motion_mu_);
    if (!motion_mu_.AwaitWithTimeout(absl::Condition(&StopAnswered, &wait), kStopAnswerTimeout)) {
      result = absl::DeadlineExceededError(
          absl::StrCat("emergency stop set, but the motion loop wrote no zero within ",
                       absl::FormatDuration(kStopAnswerTimeout)));
    } else {
      result = StopResultLocked(wait.ticket);
      if (result.ok()) stop_latency_->Observe(absl::ToDoubleSeconds(clock_->Monotonic() - asked));
    }
  }
  if (on) {
    log->warn("EMERGENCY STOP: {}{}", reason.empty() ? "requested" : reason,
              result.ok() ? "" : absl::StrCat(" (", result.message(), ")"));
  } else {
    log->warn("emergency stop cleared");
  }
  Report({});
  return result;
}

void FollowingRunner::UpdateConfig(const v1::FollowingConfig& config) {
  legd::MutexLock l(&follow_mu_);
  follower_.set_config(config);
}

following::LockSnapshot FollowingRunner::Snapshot() const {
  following::LockSnapshot s;
  {
    legd::MutexLock l(&follow_mu_);
    s = snapshot_;
    s.lock = follower_.lock();
    s.following_enabled = follower_.enabled();
  }
  legd::MutexLock l(&motion_mu_);
  s.emergency_stop = guard_.emergency_stop();
  return s;
}

following::VelocitySetpoint FollowingRunner::LastSent() const {
  legd::MutexLock l(&motion_mu_);
  return sent_;
}

following::VelocitySetpoint FollowingRunner::CommandNow() const {
  legd::MutexLock l(&motion_mu_);
  return guard_.Command(clock_->Monotonic(), clock_->Now());
}

std::optional<Rigid2> FollowingRunner::OdometryPose(const Rigid2& on_base) const {
  legd::MutexLock l(&motion_mu_);
  if (!odometry_valid_) return std::nullopt;
  return Rigid2{odometry_.x(), odometry_.y(), odometry_.yaw()} * on_base;
}

std::string FollowingRunner::Summary() const {
  std::string s;
  {
    legd::MutexLock l(&follow_mu_);
    const following::LockStatus& lock = follower_.lock();
    s = absl::StrCat("lock ", following::LockStateName(lock.state));
    if (lock.state == following::LockState::kLocked) {
      absl::StrAppend(&s, absl::StrFormat(" #%d at %.2f m", lock.track_id, lock.range_m));
    }
  }
  const following::VelocitySetpoint sent = LastSent();
  absl::StrAppend(
      &s, absl::StrFormat(" | v %.2f m/s w %.2f rad/s (%s)", sent.linear_mps, sent.angular_radps,
                          following::LimitReasonName(sent.limit_reason)));
  return s;
}

}  // namespace legd::app
