// The motion loop's handling of motor faults: zero while the motors fail,
// the fault cleared only after they have been healthy for a while.

#include "server/app/following_runner.h"

#include <atomic>
#include <cmath>
#include <functional>
#include <thread>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "server/testing/fake_clock.h"

namespace legd::app {
namespace {

// Fails every call while `fail_every` is 1, every n-th call for n > 1, none
// for 0.
class FlakyMotors final : public motors::MotorInterface {
 public:
  explicit FlakyMotors(std::atomic<int>* fail_every) : fail_every_(fail_every) {}
  absl::Status SetWheelSpeeds(double, double) override {
    const int n = fail_every_->load();
    if (n > 0 && ++calls_ % n == 0) return absl::UnavailableError("roboclaw is gone");
    return absl::OkStatus();
  }
  std::string Describe() const override { return "flaky"; }

 private:
  std::atomic<int>* fail_every_;
  int calls_ = 0;
};

class FollowingRunnerTest : public ::testing::Test {
 protected:
  FollowingRunnerTest()
      : metrics_(metrics::CreateNullRegistry()), components_(&clock_, metrics_.get()) {
    v1::DaemonConfig config;
    MaterializeDefaults(&config);
    runner_ = std::make_unique<FollowingRunner>(config.following(), config.robot(),
                                                std::make_unique<FlakyMotors>(&fail_every_),
                                                &clock_, metrics_.get(), &components_);
    runner_->Start();
  }

  v1::ComponentState Motors() const {
    for (const auto& e : components_.Snapshot()) {
      if (e.name == "motors") return e.state;
    }
    return v1::COMPONENT_STATE_UNSPECIFIED;
  }
  // Bounded wait (real time: the loop runs every 10 ms) for `state`.
  bool WaitFor(v1::ComponentState state) const {
    for (int i = 0; i < 500 && Motors() != state; ++i) absl::SleepFor(absl::Milliseconds(5));
    return Motors() == state;
  }

  // Bounded wait for the motion loop's next commands to carry (or not) the
  // driver-fault reason.
  bool WaitForFaultReason(bool faulted) const {
    const auto is = [&] {
      return (runner_->LastSent().limit_reason == following::LimitReason::kDriverFault) == faulted;
    };
    for (int i = 0; i < 500 && !is(); ++i) absl::SleepFor(absl::Milliseconds(5));
    return is();
  }

  testing::FakeClock clock_;
  std::unique_ptr<metrics::Registry> metrics_;
  daemon::ComponentRegistry components_;
  std::atomic<int> fail_every_{0};
  std::unique_ptr<FollowingRunner> runner_;
};

TEST_F(FollowingRunnerTest, AMotorFaultClearsOnceTheMotorsStayHealthy) {
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_RUNNING));
  fail_every_ = 1;
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_FAILED));
  EXPECT_TRUE(WaitForFaultReason(true));
  EXPECT_EQ(runner_->LastSent().linear_mps, 0);
  fail_every_ = 0;
  // Healthy, but not yet for 0.5 s of the daemon's clock.
  absl::SleepFor(absl::Milliseconds(100));
  clock_.Advance(absl::Milliseconds(300));
  absl::SleepFor(absl::Milliseconds(100));
  EXPECT_EQ(Motors(), v1::COMPONENT_STATE_FAILED);
  clock_.Advance(absl::Milliseconds(300));
  EXPECT_TRUE(WaitFor(v1::COMPONENT_STATE_RUNNING));
  EXPECT_TRUE(WaitForFaultReason(false));
}

TEST_F(FollowingRunnerTest, IntermittentErrorsKeepTheFault) {
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_RUNNING));
  // As with the E-stop bit, seen on every tenth command (the status read).
  fail_every_ = 10;
  ASSERT_TRUE(WaitFor(v1::COMPONENT_STATE_FAILED));
  for (int i = 0; i < 20; ++i) {
    // The daemon clock runs 2.5x real time here: an error every ~250 ms of
    // it, never the 500 ms of health that clears a fault.
    clock_.Advance(absl::Milliseconds(50));
    absl::SleepFor(absl::Milliseconds(20));
  }
  EXPECT_EQ(Motors(), v1::COMPONENT_STATE_FAILED);
  EXPECT_TRUE(WaitForFaultReason(true));
}

// Wheels with encoders whose travel the test sets.
class EncoderMotors final : public motors::MotorInterface {
 public:
  EncoderMotors(std::atomic<double>* left_m, std::atomic<double>* right_m)
      : left_m_(left_m), right_m_(right_m) {}
  absl::Status SetWheelSpeeds(double, double) override { return absl::OkStatus(); }
  std::string Describe() const override { return "encoders"; }
  absl::StatusOr<WheelTravel> ReadWheelTravel() override {
    return WheelTravel{left_m_->load(), right_m_->load()};
  }

 private:
  std::atomic<double>* left_m_;
  std::atomic<double>* right_m_;
};

// Scans from a LiDAR without odometry of its own get the wheels' pose: the
// base's pose from the encoders, then where the LiDAR sits on the base.
TEST(FollowingRunnerOdometryTest, TheLidarsPoseIsTheBasesPoseThenTheMount) {
  testing::FakeClock clock;
  auto metrics = metrics::CreateNullRegistry();
  daemon::ComponentRegistry components(&clock, metrics.get());
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  config.mutable_robot()->set_sensor_x_m(0.2);
  config.mutable_robot()->set_sensor_yaw_rad(M_PI / 2);  // looking left
  std::atomic<double> left{0}, right{0};
  FollowingRunner runner(config.following(), config.robot(),
                         std::make_unique<EncoderMotors>(&left, &right), &clock, metrics.get(),
                         &components);
  runner.Start();
  // Polls (the loop reads the encoders at 20 Hz) until the pose is near.
  const auto pose_near = [&](double x, double y, double yaw) {
    for (int i = 0; i < 300; ++i) {
      const auto p = runner.OdometryPose();
      if (p && std::hypot(p->x - x, p->y - y) < 1e-6 &&
          std::abs(std::remainder(p->yaw - yaw, 2 * M_PI)) < 1e-6) {
        return true;
      }
      absl::SleepFor(absl::Milliseconds(5));
    }
    const auto p = runner.OdometryPose();
    ADD_FAILURE() << "pose " << (p ? absl::StrCat(p->x, ", ", p->y, ", ", p->yaw) : "none")
                  << ", want " << x << ", " << y << ", " << yaw;
    return false;
  };
  EXPECT_TRUE(pose_near(0.2, 0, M_PI / 2)) << "at the start: the mount itself";
  left = 1.0;
  right = 1.0;  // one metre straight on
  EXPECT_TRUE(pose_near(1.2, 0, M_PI / 2));
  // A quarter turn left on the spot: the LiDAR swings round the base.
  const double half_track = config.following().controller().track_width_m() / 2;
  left = 1.0 - half_track * M_PI / 2;
  right = 1.0 + half_track * M_PI / 2;
  EXPECT_TRUE(pose_near(1.0, 0.2, M_PI));
  runner.Stop();
}

// Motors that keep every command they were given, in order.
class RecordingMotors final : public motors::MotorInterface {
 public:
  struct Log {
    legd::Mutex mu;
    std::vector<std::pair<double, double>> commands ABSL_GUARDED_BY(mu);
    absl::Status fail ABSL_GUARDED_BY(mu);  // returned by every write while set
    // While set, writes wait here until released (a port that stopped draining).
    bool hold_writes ABSL_GUARDED_BY(mu) = false;
    // The next write waits until Preempt() (a port slow to take one command).
    bool hold_next_write ABSL_GUARDED_BY(mu) = false;
    bool holding_one ABSL_GUARDED_BY(mu) = false;
    bool write_waiting ABSL_GUARDED_BY(mu) = false;
    bool waiting_motion ABSL_GUARDED_BY(mu) = false;  // the waiting write is not a zero
    // Preempt() was called and no zero written since: motion is refused,
    // as MotorInterface says.
    bool preempted ABSL_GUARDED_BY(mu) = false;
    int reads ABSL_GUARDED_BY(mu) = 0;
    absl::Status read_fail ABSL_GUARDED_BY(mu);  // returned by every read while set
    int Writes() const ABSL_SHARED_LOCKS_REQUIRED(mu) { return static_cast<int>(commands.size()); }
    MotionGate gate ABSL_GUARDED_BY(mu);           // as the runner set it
    std::vector<char> events ABSL_GUARDED_BY(mu);  // 'W' write, 'R' read, in order
    bool WritesReleased() const ABSL_SHARED_LOCKS_REQUIRED(mu) {
      return !hold_writes && (!holding_one || preempted);
    }
    bool WriteWaiting() const ABSL_SHARED_LOCKS_REQUIRED(mu) { return write_waiting; }
    bool SomeRead() const ABSL_SHARED_LOCKS_REQUIRED(mu) { return reads > 0; }
    bool Preempted() const ABSL_SHARED_LOCKS_REQUIRED(mu) { return preempted; }
  };
  explicit RecordingMotors(Log* log) : log_(log) {}
  absl::Status SetWheelSpeeds(double left, double right) override {
    legd::MutexLock l(&log_->mu);
    const bool motion = left != 0 || right != 0;
    if (motion && log_->preempted) return absl::CancelledError("preempted");
    log_->holding_one = std::exchange(log_->hold_next_write, false);
    log_->write_waiting = log_->hold_writes || log_->holding_one;
    log_->waiting_motion = motion;
    log_->mu.Await(absl::Condition(log_, &Log::WritesReleased));
    log_->write_waiting = false;
    const bool abandoned = log_->holding_one && motion && log_->preempted;
    log_->holding_one = false;
    if (abandoned) return absl::CancelledError("abandoned for an emergency stop");
    if (!motion) log_->preempted = false;
    log_->commands.emplace_back(left, right);
    log_->events.push_back('W');
    return log_->fail;
  }
  absl::StatusOr<WheelTravel> ReadWheelTravel() override {
    legd::MutexLock l(&log_->mu);
    ++log_->reads;
    log_->events.push_back('R');
    if (!log_->read_fail.ok()) return log_->read_fail;
    return WheelTravel{};
  }
  void Preempt() override {
    legd::MutexLock l(&log_->mu);
    log_->preempted = true;
  }
  void SetMotionGate(MotionGate gate) override {
    legd::MutexLock l(&log_->mu);
    log_->gate = std::move(gate);
  }
  std::string Describe() const override { return "recording"; }

 private:
  Log* log_;
};

// A person standing 2 m ahead in an empty room, locked on start and
// followed: the controller commands motion.
class FreshnessTest : public ::testing::Test {
 protected:
  static constexpr absl::Duration kPeriod = absl::Milliseconds(50);  // a 20 Hz LiDAR

  FreshnessTest() : metrics_(metrics::CreateNullRegistry()), components_(&clock_, metrics_.get()) {
    v1::DaemonConfig config;
    MaterializeDefaults(&config);
    config.mutable_following()->set_enabled_on_start(true);
    config.mutable_following()->mutable_lock()->set_lock_on_start(v1::LOCK_ON_START_NEAREST);
    runner_ = std::make_unique<FollowingRunner>(config.following(), config.robot(),
                                                std::make_unique<RecordingMotors>(&log_), &clock_,
                                                metrics_.get(), &components_);
    person_.id = 1;
    person_.state = tracking::PersonState::kConfirmed;
    person_.x = person_.sensor_x = 2.0;
    person_.confidence = 1;
    person_.legs = 2;
    out_.people = {person_};
    frame_.scan.angle_min_rad = -M_PI;
    frame_.scan.angle_increment_rad = 2 * M_PI / 720;
    frame_.scan.range_max_m = 30;
    frame_.scan.ranges_m.assign(720, 8.0f);  // walls 8 m away all round
    frame_.nominal_scan_period = kPeriod;
  }

  // One scan every period for `n` periods, stamped by the sensor with
  // `sensor_stamp` (and the header's own scan length `beam_span_s`).
  void Feed(int n, absl::Time sensor_stamp, double beam_span_s) {
    for (int i = 0; i < n; ++i) {
      if (i > 0) clock_.Advance(kPeriod);  // now = the last arrival at the end
      frame_.scan.acquisition_time = sensor_stamp + kPeriod * i;
      frame_.scan.beam_time_offset_s.assign(720, 0.0f);
      frame_.scan.beam_time_offset_s.back() = static_cast<float>(beam_span_s);
      frame_.completed_time = frame_.scan.acquisition_time + absl::Seconds(beam_span_s);
      runner_->OnScan(frame_, out_, ++sequence_, clock_.Monotonic());
    }
  }

  // Feeds scans until a write of motion is held in the driver (zeros are
  // let through), then calls `on_held` with the log still locked. Bounded:
  // false if none came (the loop writes every 10 ms).
  bool HoldAMotionWrite(const std::function<void(RecordingMotors::Log*)>& on_held) {
    Feed(3, clock_.Now(), 0.05);
    {
      legd::MutexLock l(&log_.mu);
      log_.hold_next_write = true;
    }
    for (int i = 0; i < 400; ++i) {
      {
        legd::MutexLock l(&log_.mu);
        if (log_.write_waiting && !log_.waiting_motion) {
          log_.holding_one = false;  // a zero: let it go, hold the next one
          log_.hold_next_write = true;
        }
        if (log_.write_waiting && log_.waiting_motion) {
          on_held(&log_);
          return true;
        }
      }
      Feed(1, clock_.Now(), 0.05);
      absl::SleepFor(absl::Milliseconds(1));
    }
    return false;
  }

  testing::FakeClock clock_;
  std::unique_ptr<metrics::Registry> metrics_;
  daemon::ComponentRegistry components_;
  RecordingMotors::Log log_;
  std::unique_ptr<FollowingRunner> runner_;
  tracking::TrackedPerson person_;
  pipeline::PipelineOutput out_;
  ScanFrame frame_;
  uint64_t sequence_ = 0;
};

struct FreshnessCase {
  const char* name;
  absl::Duration sensor_offset;  // of the sensor's stamps from the wall clock
  double beam_span_s;            // the last beam's offset the header implies
  absl::Duration wall_step;      // the wall clock stepped after the last scan
};

class FreshnessCases : public FreshnessTest, public ::testing::WithParamInterface<FreshnessCase> {};

// Whatever the sensor's stamps or the wall clock do, the wheels stop
// within two scan periods of the last arrival: the setpoint guard reads
// the host's monotonic clock and nothing else.
TEST_P(FreshnessCases, TheWheelsStopWithinTwoScanPeriodsOfTheLastArrival) {
  const FreshnessCase& c = GetParam();
  Feed(40, clock_.Now() + c.sensor_offset, c.beam_span_s);
  clock_.StepWall(c.wall_step);
  const following::VelocitySetpoint moving = runner_->CommandNow();
  ASSERT_GT(moving.linear_mps, 0.05) << "the target is followed while scans come";
  clock_.Advance(kPeriod);
  EXPECT_GT(runner_->CommandNow().linear_mps, 0)
      << "one period after the last scan it is still fresh";
  clock_.Advance(kPeriod * 0.5);  // 1.5 periods: the configured timeout
  const following::VelocitySetpoint stopped = runner_->CommandNow();
  EXPECT_EQ(stopped.left_wheel_mps, 0);
  EXPECT_EQ(stopped.right_wheel_mps, 0);
  EXPECT_EQ(stopped.limit_reason, following::LimitReason::kStaleScan);
}

INSTANTIATE_TEST_SUITE_P(
    SensorAndWallClocks, FreshnessCases,
    ::testing::Values(
        FreshnessCase{"OnTime", absl::ZeroDuration(), 0.05, absl::ZeroDuration()},
        FreshnessCase{"StampsInTheFuture", absl::Seconds(30), 0.05, absl::ZeroDuration()},
        FreshnessCase{"StampsInThePast", -absl::Hours(2), 0.05, absl::ZeroDuration()},
        // A header with scan_frequency 1 mHz: the last beam 1000 s on.
        FreshnessCase{"AScanStamped1000sAhead", absl::ZeroDuration(), 1000, absl::ZeroDuration()},
        FreshnessCase{"WallClockStepsBackAnHour", absl::ZeroDuration(), 0.05, -absl::Hours(1)},
        FreshnessCase{"WallClockStepsForwardAnHour", absl::ZeroDuration(), 0.05, absl::Hours(1)}),
    [](const ::testing::TestParamInfo<FreshnessCase>& i) { return std::string(i.param.name); });

// The gate a driver asks before each try of a motion command (a retry
// after a missing acknowledgement goes out later than the command was
// decided): open while the data is fresh, shut from the timeout after the
// last arrival and by an emergency stop.
// Daemon.UpdateConfig reaches the running controller: the next scan's
// setpoint keeps to the lower speed limit, and the lock stays.
TEST_F(FreshnessTest, AnUpdatedSpeedLimitHoldsFromTheNextScan) {
  Feed(40, clock_.Now(), 0.05);
  ASSERT_GT(runner_->CommandNow().linear_mps, 0.15) << "the target is followed";
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  config.mutable_following()->set_enabled_on_start(true);
  config.mutable_following()->mutable_controller()->set_max_linear_mps(0.1);
  runner_->UpdateConfig(config.following());
  clock_.Advance(kPeriod);
  Feed(5, clock_.Now(), 0.05);
  const following::VelocitySetpoint slower = runner_->CommandNow();
  EXPECT_LE(slower.linear_mps, 0.1 + 1e-9);
  EXPECT_GT(slower.linear_mps, 0) << "still following, within the new limit";
  EXPECT_EQ(runner_->Snapshot().lock.state, following::LockState::kLocked);
}

TEST_F(FreshnessTest, TheMotorsGateShutsWhenTheDataGoesStale) {
  runner_->Start();
  motors::MotorInterface::MotionGate gate;
  {
    legd::MutexLock l(&log_.mu);
    gate = log_.gate;
  }
  ASSERT_TRUE(gate) << "the runner gives the motors its gate";
  EXPECT_LE(gate(), absl::ZeroDuration()) << "no data yet";
  Feed(40, clock_.Now(), 0.05);
  ASSERT_GT(runner_->CommandNow().linear_mps, 0.05);
  EXPECT_EQ(gate(), kPeriod * 1.5)
      << "the timeout (1.5 periods) from the last arrival, which is now";
  clock_.Advance(kPeriod * 1.5 - absl::Milliseconds(3));
  EXPECT_EQ(gate(), absl::Milliseconds(3));
  clock_.Advance(absl::Milliseconds(4));
  EXPECT_LE(gate(), absl::ZeroDuration()) << "stale: a retry of the motion command must not go out";
  Feed(5, clock_.Now(), 0.05);
  EXPECT_GT(gate(), absl::ZeroDuration());
  // Through the guard's e-stop (the call returns once its zero is out).
  ASSERT_TRUE(runner_->SetEmergencyStop(true, "test").ok());
  EXPECT_LE(gate(), absl::ZeroDuration()) << "an e-stop shuts it";
  runner_->Stop();
}

// A command the driver gave up at the gate, or whose status read gave way
// (ABORTED), and an encoder read that gave way: no driver fault, and the
// robot goes on following on fresh data.
TEST_F(FreshnessTest, CommandsAndReadsThatGaveWayAreNoFault) {
  // Feeds scans (the loop writes every 10 ms, reads every 5th write) until
  // `done` holds; bounded. A fault would show for 500 ms of this fake time
  // (ten scans): it is looked for after every one.
  bool faulted = false;
  const auto feed_until = [this, &faulted](const std::function<bool()>& done) {
    for (int i = 0; i < 2000; ++i) {
      clock_.Advance(kPeriod);  // a scan a period, as a 20 Hz LiDAR sends them
      Feed(1, clock_.Now(), 0.05);
      faulted =
          faulted || runner_->CommandNow().limit_reason == following::LimitReason::kDriverFault;
      {
        legd::MutexLock l(&log_.mu);
        if (done()) return true;
      }
      absl::SleepFor(absl::Milliseconds(1));
    }
    return false;
  };
  {
    legd::MutexLock l(&log_.mu);
    log_.read_fail = absl::AbortedError("gave way: the wheels' command went stale");
  }
  runner_->Start();
  ASSERT_TRUE(feed_until([this]() ABSL_NO_THREAD_SAFETY_ANALYSIS { return log_.reads >= 5; }));
  EXPECT_FALSE(faulted) << "reads that gave way";
  int writes = 0;
  {
    legd::MutexLock l(&log_.mu);
    log_.fail = absl::AbortedError("given up: the data behind it went stale");
    writes = log_.Writes();
  }
  ASSERT_TRUE(
      feed_until([&]() ABSL_NO_THREAD_SAFETY_ANALYSIS { return log_.Writes() >= writes + 20; }));
  EXPECT_FALSE(faulted) << "commands given up";
  EXPECT_GT(runner_->CommandNow().linear_mps, 0.05) << "still following";
  runner_->Stop();
}

// A forward step of the wall clock does not stop a robot that has data.
TEST_F(FreshnessTest, AWallClockStepDoesNotStopARobotThatHasData) {
  Feed(40, clock_.Now(), 0.05);
  clock_.StepWall(absl::Hours(1));
  Feed(5, clock_.Now(), 0.05);
  EXPECT_GT(runner_->CommandNow().linear_mps, 0.05);
  clock_.StepWall(-absl::Hours(2));
  Feed(5, clock_.Now(), 0.05);
  EXPECT_GT(runner_->CommandNow().linear_mps, 0.05);
}

// A robot with a front and a back LiDAR, both watching the stop zone, at
// 20 Hz each: people come on the base, each scan in its LiDAR's frame.
class TwoLidarsTest : public FreshnessTest {
 protected:
  TwoLidarsTest() {
    v1::DaemonConfig config;
    MaterializeDefaults(&config);
    config.mutable_following()->set_enabled_on_start(true);
    config.mutable_following()->mutable_lock()->set_lock_on_start(v1::LOCK_ON_START_NEAREST);
    runner_ = std::make_unique<FollowingRunner>(
        config.following(), config.robot(), std::make_unique<RecordingMotors>(&log_), &clock_,
        metrics_.get(), &components_, nullptr,
        std::vector<FollowingRunner::Lidar>{{Rigid2{0.3, 0, 0}, true},
                                            {Rigid2{-0.3, 0, M_PI}, true}});
  }
  // One scan of LiDAR `lidar`, arrived now.
  void Scan(size_t lidar) {
    frame_.scan.acquisition_time = clock_.Now();
    runner_->OnScan(frame_, out_, ++sequence_, clock_.Monotonic(), lidar);
  }
  // Both, `n` times a period, the back one half a period after the front one.
  void FeedBoth(int n) {
    for (int i = 0; i < n; ++i) {
      Scan(0);
      clock_.Advance(kPeriod / 2);
      Scan(1);
      clock_.Advance(kPeriod / 2);
    }
  }
};

TEST_F(TwoLidarsTest, TheWheelsWaitForEveryLidarOfTheStopZone) {
  for (int i = 0; i < 20; ++i) {
    Scan(0);
    clock_.Advance(kPeriod);
  }
  EXPECT_EQ(runner_->CommandNow().linear_mps, 0) << "nothing is known yet behind the robot";
  FeedBoth(10);
  EXPECT_GT(runner_->CommandNow().linear_mps, 0.05);
}

TEST_F(TwoLidarsTest, ASilentBackLidarStopsTheWheelsThoughTheFrontOneStreams) {
  FeedBoth(20);
  ASSERT_GT(runner_->CommandNow().linear_mps, 0.05);
  // From here the front one alone: its scans keep coming every period.
  for (int i = 0; i < 4; ++i) {
    clock_.Advance(kPeriod / 2);
    Scan(0);
    clock_.Advance(kPeriod / 2);
  }
  const following::VelocitySetpoint stopped = runner_->CommandNow();
  EXPECT_EQ(stopped.linear_mps, 0);
  EXPECT_EQ(stopped.limit_reason, following::LimitReason::kStaleScan);
}

TEST_F(TwoLidarsTest, AnObstacleOneLidarSawStopsTheRobotAtTheOthersScan) {
  FeedBoth(20);
  ASSERT_GT(runner_->CommandNow().linear_mps, 0.05);
  // A box 0.4 m ahead of the base, 0.1 m ahead of the front LiDAR.
  ScanFrame clear = frame_;
  const int ahead = 360;  // beam at 0 rad
  for (int b = ahead - 40; b <= ahead + 40; ++b) frame_.scan.ranges_m[b] = 0.1f;
  Scan(0);
  clock_.Advance(kPeriod / 2);
  // The back LiDAR's scan cannot see it; its step still does.
  frame_ = clear;
  Scan(1);
  // No way on (it turns in place to look for one round the box).
  EXPECT_EQ(runner_->CommandNow().linear_mps, 0);
  EXPECT_NE(runner_->CommandNow().limit_reason, following::LimitReason::kNone);
}

// The motion loop itself (real time, 100 Hz) sends the zero once the data
// stops: the wheels' last command is zero within the timeout plus a tick.
TEST_F(FreshnessTest, TheMotionLoopSendsTheZeroWhenTheDataStops) {
  runner_->Start();
  Feed(40, clock_.Now() + absl::Seconds(1000), 1000);
  for (int i = 0; i < 200 && runner_->LastSent().linear_mps <= 0; ++i)
    absl::SleepFor(absl::Milliseconds(2));
  ASSERT_GT(runner_->LastSent().linear_mps, 0);
  clock_.Advance(kPeriod * 1.5);
  for (int i = 0; i < 500 && runner_->LastSent().linear_mps != 0; ++i)
    absl::SleepFor(absl::Milliseconds(2));
  EXPECT_EQ(runner_->LastSent().limit_reason, following::LimitReason::kStaleScan);
  legd::MutexLock l(&log_.mu);
  ASSERT_FALSE(log_.commands.empty());
  EXPECT_EQ(log_.commands.back(), std::make_pair(0.0, 0.0));
}

// EmergencyStop returns once a zero computed after it is on the wire: no
// command from before it may reach the motors after it returned.
TEST_F(FreshnessTest, AnEmergencyStopReturnsOnlyOnceItsZeroIsWritten) {
  runner_->Start();
  for (int round = 0; round < 20; ++round) {
    ASSERT_TRUE(runner_->SetEmergencyStop(false, "").ok());
    Feed(3, clock_.Now(), 0.05);
    // Moving again, then stopped from another thread at a random point of
    // the loop's tick.
    absl::SleepFor(absl::Microseconds(100 * round));
    size_t written_at_stop;
    ASSERT_TRUE(runner_->SetEmergencyStop(true, "test").ok());
    {
      legd::MutexLock l(&log_.mu);
      written_at_stop = log_.commands.size();
      ASSERT_FALSE(log_.commands.empty());
      EXPECT_EQ(log_.commands.back(), std::make_pair(0.0, 0.0)) << "round " << round;
    }
    absl::SleepFor(absl::Milliseconds(15));
    legd::MutexLock l(&log_.mu);
    for (size_t i = written_at_stop; i < log_.commands.size(); ++i) {
      EXPECT_EQ(log_.commands[i], std::make_pair(0.0, 0.0))
          << "round " << round << ", command " << i;
    }
  }
}

TEST_F(FreshnessTest, AnEmergencyStopSaysSoWhenTheMotorsRefuseTheZero) {
  runner_->Start();
  {
    legd::MutexLock l(&log_.mu);
    log_.fail = absl::UnavailableError("roboclaw is gone");
  }
  const absl::Status s = runner_->SetEmergencyStop(true, "test");
  EXPECT_EQ(s.code(), absl::StatusCode::kUnavailable) << s;
  EXPECT_TRUE(runner_->Snapshot().emergency_stop) << "latched all the same";
}

TEST_F(FreshnessTest, AnEmergencyStopThatNoWriteAnswersTimesOutAndStaysSet) {
  runner_->Start();
  for (int i = 0; i < 200; ++i) {
    {
      legd::MutexLock l(&log_.mu);
      if (!log_.commands.empty()) break;
    }
    absl::SleepFor(absl::Milliseconds(5));
  }
  {
    legd::MutexLock l(&log_.mu);
    log_.hold_writes = true;  // the port stopped draining
  }
  const absl::Status s = runner_->SetEmergencyStop(true, "test");
  EXPECT_EQ(s.code(), absl::StatusCode::kDeadlineExceeded) << s;
  EXPECT_TRUE(runner_->Snapshot().emergency_stop);
  legd::MutexLock l(&log_.mu);
  log_.hold_writes = false;
}

// A motion command still in the driver when the stop comes (the port slow
// to take it) is abandoned: it never reaches the wire, the stop's zero
// follows at once, and that is no motor fault.
TEST_F(FreshnessTest, AMotionCommandInProgressWhenTheStopComesNeverReachesTheWire) {
  runner_->Start();
  ASSERT_TRUE(HoldAMotionWrite([](RecordingMotors::Log*) {}))
      << "a motion command waits in the driver";
  size_t written_before;
  {
    legd::MutexLock l(&log_.mu);
    written_before = log_.commands.size();
  }
  const absl::Status s = runner_->SetEmergencyStop(true, "test");
  EXPECT_TRUE(s.ok()) << s;
  // Set under the motion lock (the status registry is updated off the
  // loop's thread, later); read before the log's lock, which the loop
  // holds while it writes and then takes the motion lock.
  EXPECT_NE(runner_->LastSent().limit_reason, following::LimitReason::kDriverFault)
      << "no motor fault";
  legd::MutexLock l(&log_.mu);
  ASSERT_GT(log_.commands.size(), written_before) << "the stop's zero was written";
  for (size_t i = written_before; i < log_.commands.size(); ++i) {
    EXPECT_EQ(log_.commands[i], std::make_pair(0.0, 0.0)) << "command " << i;
  }
}

// A driver that abandoned a command (preempted) takes no motion until a
// zero is written: the loop writes that zero next, even when no stop holds
// the guard at zero any more, and then motion resumes.
TEST_F(FreshnessTest, AfterAnAbandonedCommandAZeroGoesOutAndMotionResumes) {
  runner_->Start();
  size_t written_before = 0;
  // A preemption of the driver's own, with no e-stop in the runner; what
  // comes after is counted from there.
  ASSERT_TRUE(HoldAMotionWrite([&](RecordingMotors::Log* log) ABSL_EXCLUSIVE_LOCKS_REQUIRED(
                                   log->mu) {
    log->preempted = true;
    written_before = log->commands.size();
  })) << "a motion command waits in the driver";
  // Bounded wait for motion written again (the loop runs every 10 ms).
  const auto moving_again = [&]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(log_.mu) {
    for (size_t k = written_before; k < log_.commands.size(); ++k) {
      if (log_.commands[k] != std::make_pair(0.0, 0.0)) return true;
    }
    return false;
  };
  bool resumed = false;
  for (int i = 0; i < 400 && !resumed; ++i) {
    Feed(1, clock_.Now(), 0.05);
    absl::SleepFor(absl::Milliseconds(2));
    legd::MutexLock l(&log_.mu);
    resumed = moving_again();
  }
  EXPECT_TRUE(resumed) << "motion resumed";
  legd::MutexLock l(&log_.mu);
  ASSERT_GT(log_.commands.size(), written_before);
  EXPECT_EQ(log_.commands[written_before], std::make_pair(0.0, 0.0))
      << "a zero first, after the abandoned command";
}

// An e-stop set and cleared between two scans: the next scan's setpoint
// starts from rest, within the acceleration limit, not at the speed from
// before the stop.
TEST_F(FreshnessTest, AfterABriefEmergencyStopMotionRestartsFromRest) {
  runner_->Start();
  Feed(40, clock_.Now(), 0.05);
  const double before = runner_->CommandNow().linear_mps;
  ASSERT_GT(before, 0.3);
  ASSERT_TRUE(runner_->SetEmergencyStop(true, "test").ok());
  ASSERT_TRUE(runner_->SetEmergencyStop(false, "").ok());
  clock_.Advance(kPeriod);
  Feed(1, clock_.Now(), 0.05);
  // 1.5 m/s^2 over one 50 ms step at the most.
  EXPECT_LE(runner_->CommandNow().linear_mps, 1.5 * 0.05 + 1e-9) << "was " << before;
}

// An e-stop after the motion loop ended is answered by the shutdown's
// zero, or says that nothing took it.
TEST_F(FreshnessTest, AnEmergencyStopAfterShutdownSaysWhatTheLastWriteWas) {
  runner_->Start();
  runner_->Stop();
  EXPECT_TRUE(runner_->SetEmergencyStop(true, "late").ok());
  {
    legd::MutexLock l(&log_.mu);
    ASSERT_FALSE(log_.commands.empty());
    EXPECT_EQ(log_.commands.back(), std::make_pair(0.0, 0.0));
  }
  v1::DaemonConfig config;
  MaterializeDefaults(&config);
  RecordingMotors::Log failing;
  {
    legd::MutexLock l(&failing.mu);
    failing.fail = absl::UnavailableError("roboclaw is gone");
  }
  FollowingRunner never_stopped(config.following(), config.robot(),
                                std::make_unique<RecordingMotors>(&failing), &clock_,
                                metrics_.get(), &components_);
  never_stopped.Start();
  never_stopped.Stop();
  EXPECT_EQ(never_stopped.SetEmergencyStop(true, "late").code(), absl::StatusCode::kUnavailable);
}

// The motion loop reports each turn it completes (what feeds systemd's
// watchdog), and none while it is stuck in a motor write.
TEST_F(FreshnessTest, TheLoopReportsItsTurnsAndNoneWhileAWriteHangs) {
  std::atomic<int> turns{0};
  std::atomic<int64_t> last_ns{0};
  runner_->Start([&](MonoTime now) {
    last_ns = absl::ToInt64Nanoseconds(now.since_epoch());
    ++turns;
  });
  const absl::Time deadline = absl::Now() + absl::Seconds(20);
  while (turns.load() < 3 && absl::Now() < deadline) absl::SleepFor(absl::Milliseconds(1));
  ASSERT_GE(turns.load(), 3);
  EXPECT_EQ(last_ns.load(), absl::ToInt64Nanoseconds(clock_.Monotonic().since_epoch()))
      << "reported on the runner's clock";
  int held_at;
  {
    legd::MutexLock l(&log_.mu);
    log_.hold_writes = true;
    ASSERT_TRUE(log_.mu.AwaitWithTimeout(
        absl::Condition(&log_, &RecordingMotors::Log::WriteWaiting), absl::Seconds(2)));
    held_at = turns.load();
  }
  // Ten of the loop's periods in a write that does not return: no turn.
  absl::SleepFor(absl::Milliseconds(100));
  EXPECT_EQ(turns.load(), held_at) << "a turn reported while the write hung";
  {
    legd::MutexLock l(&log_.mu);
    log_.hold_writes = false;
  }
  while (turns.load() < held_at + 2 && absl::Now() < deadline)
    absl::SleepFor(absl::Milliseconds(1));
  EXPECT_GE(turns.load(), held_at + 2) << "turns resume once the write returns";
  runner_->Stop();
}

// While a stop waits for its zero, the encoder read that falls due is
// skipped: the zero goes first. Each round stops the robot while the loop
// is stuck in a write; over ten rounds some of those writes fall on a tick
// whose read is due (every fifth).
TEST_F(FreshnessTest, ReadsAreSkippedWhileAStopIsPending) {
  runner_->Start();
  for (int round = 0; round < 10; ++round) {
    size_t before;
    {
      legd::MutexLock l(&log_.mu);
      log_.hold_writes = true;
      // The loop is now blocked in (or about to enter) a write; counted
      // from there, after any read the tick before it made.
      ASSERT_TRUE(log_.mu.AwaitWithTimeout(
          absl::Condition(&log_, &RecordingMotors::Log::WriteWaiting), absl::Seconds(2)));
      before = log_.events.size();
    }
    std::thread stopper([&] { EXPECT_TRUE(runner_->SetEmergencyStop(true, "test").ok()); });
    {
      legd::MutexLock l(&log_.mu);
      // The stop is pending once it has preempted the driver, which it does
      // after counting itself (a fixed sleep here was too short under ASan).
      EXPECT_TRUE(log_.mu.AwaitWithTimeout(absl::Condition(&log_, &RecordingMotors::Log::Preempted),
                                           absl::Seconds(2)));
      log_.hold_writes = false;
    }
    stopper.join();
    {
      legd::MutexLock l(&log_.mu);
      // The held write, then the stop's zero: no read between them.
      ASSERT_GE(log_.events.size(), before + 2);
      EXPECT_EQ(log_.events[before], 'W');
      EXPECT_EQ(log_.events[before + 1], 'W')
          << "round " << round << ": a read went before the stop's zero";
    }
    ASSERT_TRUE(runner_->SetEmergencyStop(false, "").ok());
  }
  // Reads go on once no stop is pending (one every fifth tick; bounded
  // wait: the rounds above may leave no tick between stops for one).
  legd::MutexLock l(&log_.mu);
  log_.mu.AwaitWithTimeout(absl::Condition(&log_, &RecordingMotors::Log::SomeRead),
                           absl::Seconds(2));
  EXPECT_GT(log_.reads, 0) << "reads happen when no stop is pending";
}

}  // namespace
}  // namespace legd::app
