// Fault soak: legd driving a RoboClaw (pty emulator) from an R2000
// (emulator over loopback, rendering a simulated person) while every fault
// is injected in turn and then at random, 32 subscribers stream and clients
// come and go. Short form in CI; LEGD_SOAK_SECONDS sets the random phase of
// the long form (docs/reliability.md).
//
// What it holds legd to:
//  - the daemon never exits and always answers;
//  - the wheels never turn on stale data: a non-zero command reaches the
//    motor controller only while the LiDAR has sent a scan within the last
//    two scan periods (checked over the whole run, every 2 ms);
//  - on a motor fault the controller is sent nothing but zero from two scan
//    periods after it (plus one status read for faults only a status read
//    shows, or the tries of the unanswered command) until the fault has
//    been gone for the 0.5 s that clears it;
//  - after each fault legd reconnects by itself and motion resumes (the
//    test re-locks the person only if the lock was lost);
//  - health and metrics show each fault while it lasts;
//  - packets whose headers lie about the configured scan (frequency, count)
//    or that the sensor flags unusable are no data: the wheels stop on them
//    as on silence;
//  - the sensor's clock stepped 1000 s ahead or an hour behind, and legd's
//    wall clock stepped an hour either way, change nothing: following goes
//    on;
//  - resident memory grows < 5 % after the warm-up, no descriptor leaks.

#include <pthread.h>
#include <sched.h>
#include <signal.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <thread>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/mutex.h"
#include "client/legd_client.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "drivers/roboclaw/roboclaw_emulator.h"
#include "grpcpp/create_channel.h"
#include "gtest/gtest.h"
#include "legd/v1/following_service.grpc.pb.h"
#include "legd/v1/perception_service.grpc.pb.h"
#include "sim/scenario_loader.h"
#include "sim/sim_scene.h"
#include "tests/testing/daemon_process.h"
#include "tests/testing/metrics_text.h"
#include "tests/testing/pacing_scenario.h"

namespace legd {
namespace {

constexpr absl::Duration kScanPeriod = absl::Milliseconds(50);  // 20 Hz
// Debian's libfaketime (scripts/install-deps).
constexpr char kLibFaketime[] = "/usr/lib/x86_64-linux-gnu/faketime/libfaketime.so.1";
// The motor controller's status (E-stop and error bits, read-reply CRC) is
// read every 5th command at 100 Hz, with up to 6 tries on a bad reply.
constexpr absl::Duration kStatusReadBound = absl::Milliseconds(120);
// A command the controller does not acknowledge fails after its three tries
// (20 ms reply timeout + 12 ms quiet gap each); the zero goes out after it.
constexpr absl::Duration kUnansweredCommand = absl::Milliseconds(96);
// legd lifts a motor fault after this long without errors; errors the
// status read shows are seen only every 50 ms, so the last one may come up
// to that long before the fault is really gone.
constexpr absl::Duration kMotorFaultClear = absl::Milliseconds(450);
// Through a fault that leaves the data usable, the wheels are never still
// longer than this: well above a scan or two the loaded host delays, well
// below the outage of a stopped watchdog (1 s here) and a reconnect.
constexpr absl::Duration kLongestStill = absl::Milliseconds(500);
// Sampling slack of the 2 ms monitor.
constexpr absl::Duration kSlack = absl::Milliseconds(6);
// The monitor samples every 2 ms; a sample this much later means the test
// process stood still (reported, for reading a failure).
constexpr absl::Duration kMonitorPause = absl::Milliseconds(20);

// One person pacing across 2.5 m in front of the (static) robot, so that
// following always commands motion.

struct WheelSample {
  absl::Time t;                // before the emulators were read
  absl::Time packets_read_at;  // once the packet count was read
  absl::Time after;            // once both were read
  absl::Time
      line_read_at;  // the motor emulator's: the motion state holds legd's commands until then
  bool commanded_motion = false;  // the controller's last command was not zero
  // Usable packets the LiDAR emulator sent so far: not those a header lie
  // or an error flag spoils, which legd must not move on.
  uint64_t packets_sent = 0;
};

struct SetpointSample {
  absl::Time t;
  bool motion = false;
  v1::LimitReason reason = v1::LIMIT_REASON_UNSPECIFIED;
};

enum class Side { kLidar, kMotors, kHost };

struct Fault {
  std::string name;
  Side side;
  std::function<void()> inject;
  std::function<void()> clear;
  absl::Duration detection_bound;  // motor side: setpoints zero this long after inject
  // How long the fault takes to bite: an ignored watchdog expires only
  // after its timeout.
  absl::Duration takes_effect_after = absl::ZeroDuration();
  // The data stays usable (a sensor clock far off): legd must keep following.
  bool keeps_data = false;
};

struct FaultRecord {
  std::string name;
  Side side;
  absl::Time injected, cleared;
  absl::Duration detection_bound;
  absl::Duration takes_effect_after;
  bool keeps_data = false;
  size_t log_from = 0, log_to = 0;  // what legd logged while it lasted
  bool health_showed_it = false;
  bool resumed = false;
  double resyncs_before = 0, resyncs_after = 0;
};

size_t ResidentKb(int pid) {
  std::ifstream in(absl::StrCat("/proc/", pid, "/status"));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoul(line.substr(6));
  }
  return 0;
}

size_t OpenFds(int pid) {
  size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(absl::StrCat("/proc/", pid, "/fd"))) {
    (void)e;
    ++n;
  }
  return n;
}

void EmulatorThreadsRealtime(bool on) {
  sched_param p{};
  p.sched_priority = on ? 60 : 0;
  (void)pthread_setschedparam(pthread_self(), on ? SCHED_FIFO : SCHED_OTHER, &p);
}

class FaultSoakTest : public ::testing::Test {
 protected:
  virtual std::string LidarTransport() const { return "tcp"; }

  void SetUp() override {
    dir_ = testing::MakeTempDir();
    // The emulators stand for hardware, which answers whatever the host's
    // load: their threads run at real-time priority where the test may
    // (threads inherit it from this one), so a reply stuck behind the
    // test's own 32 subscribers is not taken for legd's lateness.
    EmulatorThreadsRealtime(true);
    auto scenario = sim::ParseScenario(testing::kPacingScenario, "soak");
    ASSERT_TRUE(scenario.ok()) << scenario.status();
    r2000::R2000Emulator::Options lidar;
    lidar.scene = std::make_shared<sim::SimScene>(*scenario, 1);
    lidar.reboot_time = absl::Seconds(2);
    auto emu = r2000::R2000Emulator::Start(lidar);
    ASSERT_TRUE(emu.ok()) << emu.status();
    lidar_ = std::move(*emu);
    auto rc = roboclaw::RoboClawEmulator::Start(0x80, dir_ + "/roboclaw-by-id");
    ASSERT_TRUE(rc.ok()) << rc.status();
    motors_ = std::move(*rc);
    EmulatorThreadsRealtime(false);
    const std::string cfg = dir_ + "/legd.textproto";
    std::ofstream(cfg)
        << "following { enabled_on_start: true lock { lock_on_start: LOCK_ON_START_NEAREST } }\n";
    // legd's wall clock is libfaketime's, offset by what the soak writes
    // to this file (read at most once a second); its monotonic clock is
    // the host's.
    wall_offset_file_ = dir_ + "/wall-offset";
    ASSERT_TRUE(std::filesystem::exists(kLibFaketime))
        << kLibFaketime << " (scripts/install-deps installs libfaketime)";
    // The mechanism works here: a process under it an hour ahead sees so.
    std::ofstream(wall_offset_file_) << "+3600\n";
    const testing::CommandResult date = testing::RunCommand(
        {"/usr/bin/env", "LD_PRELOAD=" + std::string(kLibFaketime),
         "FAKETIME_TIMESTAMP_FILE=" + wall_offset_file_, "DONT_FAKE_MONOTONIC=1",
         "FAKETIME_DONT_FAKE_MONOTONIC=1", "/bin/date", "+%s"},
        dir_);
    ASSERT_EQ(date.exit_code, 0) << date.err;
    EXPECT_NEAR(std::atof(date.out.c_str()) - absl::ToUnixSeconds(absl::Now()), 3600, 60)
        << date.out << date.err;
    std::ofstream(wall_offset_file_) << "+0\n";
    auto d = testing::DaemonProcess::Start(
        dir_,
        {"--config=" + cfg,
         absl::StrCat("--lidar=r2000://127.0.0.1:", lidar_->http_port(),
                      "?scan_frequency_hz=20&samples_per_scan=900&watchdog_timeout_ms=1000&data_"
                      "timeout_ms=500",
                      "&transport=", LidarTransport()),
         "--motors=roboclaw://" + motors_->device() + "?serial_timeout_ms=300"},
        absl::Seconds(20),
        {"LD_PRELOAD=" + std::string(kLibFaketime), "FAKETIME_TIMESTAMP_FILE=" + wall_offset_file_,
         "FAKETIME_CACHE_DURATION=1", "FAKETIME_DONT_FAKE_MONOTONIC=1", "DONT_FAKE_MONOTONIC=1"});
    ASSERT_TRUE(d.ok()) << d.status();
    daemon_ = std::move(*d);
    client_ = std::make_unique<client::LegdClient>(daemon_->grpc_address(), absl::Seconds(5));
  }

  void TearDown() override {
    stop_ = true;
    for (auto& t : threads_) t.join();
    if (daemon_ != nullptr) {
      daemon_->process().Signal(SIGTERM);
      daemon_->process().Wait(absl::Seconds(5));
    }
    daemon_.reset();
    motors_.reset();
    lidar_.reset();
    std::filesystem::remove_all(dir_);
  }

  // Samples the controller's commands and the LiDAR's output every 2 ms.
  void StartMonitor() {
    threads_.emplace_back([this] {
      while (!stop_) {
        WheelSample s;
        s.t = absl::Now();
        s.packets_sent = lidar_->stats().usable_packets_sent;
        s.packets_read_at = absl::Now();
        const auto w = motors_->wheels();
        s.commanded_motion = w.last_commanded_qpps[0] != 0 || w.last_commanded_qpps[1] != 0;
        s.line_read_at = w.line_read_at;
        s.after = absl::Now();
        {
          legd::MutexLock l(&mu_);
          wheels_.push_back(s);
        }
        absl::SleepFor(absl::Milliseconds(2));
      }
    });
    // legd's own setpoints, as a client sees them.
    threads_.emplace_back([this] {
      client::LegdClient c(daemon_->grpc_address(), absl::Seconds(5));
      while (!stop_) {
        (void)c.WatchVelocitySetpoints(
            {},
            [this](const v1::VelocitySetpoint& sp) {
              legd::MutexLock l(&mu_);
              setpoints_.push_back({absl::Now(),
                                    sp.left_wheel_mps() != 0 || sp.right_wheel_mps() != 0,
                                    sp.limit_reason()});
              return !stop_;
            },
            absl::Seconds(5));
      }
    });
  }

  // 32 subscribers over the five streams for the whole run, and a client
  // connecting, streaming briefly and leaving, over and over.
  void StartClients() {
    for (int i = 0; i < 32; ++i) {
      threads_.emplace_back([this, i] {
        client::LegdClient c(daemon_->grpc_address(), absl::Seconds(5));
        const auto frame = [this](const auto&) {
          ++frames_;
          return !stop_;
        };
        while (!stop_) {
          absl::Status s;
          switch (i % 5) {
            case 0:
              s = c.WatchScans({}, frame, absl::Seconds(30));
              break;
            case 1:
              s = c.WatchLegClusters({}, frame, absl::Seconds(30));
              break;
            case 2:
              s = c.WatchTracks({}, frame, absl::Seconds(30));
              break;
            case 3:
              s = c.WatchTargetLock({}, frame, absl::Seconds(30));
              break;
            default:
              s = c.WatchVelocitySetpoints({}, frame, absl::Seconds(30));
              break;
          }
          if (s.ok() || stop_) continue;
          if (stream_errors_++ == 0) {
            legd::MutexLock l(&mu_);
            first_stream_error_ = absl::StrCat(
                "subscriber ", i, " at ", absl::FormatDuration(absl::Now() - start_), " during ",
                current_fault_.empty() ? "no fault" : current_fault_, ": ", s.ToString());
          }
          // A real subscriber backs off; without it one broken channel is
          // thousands of errors in a tight loop.
          absl::SleepFor(absl::Milliseconds(200));
        }
      });
    }
    threads_.emplace_back([this] {
      while (!stop_) {
        if (churn_paused_) {
          absl::SleepFor(absl::Milliseconds(20));
          continue;
        }
        client::LegdClient c(daemon_->grpc_address(), absl::Seconds(5));
        (void)c.GetStatus();
        (void)c.WatchTracks(
            {}, [](const v1::TrackFrame&) { return true; }, absl::Milliseconds(200));
        ++churned_;
      }
    });
  }

  // Samples where the controller was commanded motion more than two scan
  // periods after the LiDAR last sent data (the first few reported).
  //
  // Both sides are bounded the safe way for legd: the motion as of when the
  // motor emulator last drained its line (legd had written nothing but it
  // by then; a host or scheduler that holds up this process must not make
  // a zero still unread look like motion), the last data from just after
  // the packet count was read. (A pty hands the master what the slave
  // wrote through a kernel worker, so bytes written a moment before a
  // drain may miss it: a false alarm at worst, never a hidden one.)
  int StaleMotionSamples(const std::vector<FaultRecord>& records = {})
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    const auto during = [&](absl::Time t) {
      std::string name = "no fault";
      for (const auto& r : records) {
        if (t >= r.injected && t <= r.cleared + absl::Seconds(1)) name = r.name;
      }
      return name;
    };
    int stale_motion = 0;
    size_t pauses = 0;
    absl::Duration longest_pause, longest_lag;
    std::optional<absl::Time> last_packet;
    for (size_t i = 1; i < wheels_.size(); ++i) {
      const WheelSample& w = wheels_[i];
      if (w.t - wheels_[i - 1].after > kMonitorPause) ++pauses;
      longest_pause = std::max(longest_pause, w.t - wheels_[i - 1].after);
      if (w.commanded_motion) longest_lag = std::max(longest_lag, w.t - w.line_read_at);
      if (w.packets_sent != wheels_[i - 1].packets_sent) last_packet = w.packets_read_at;
      if (w.commanded_motion && last_packet &&
          w.line_read_at - *last_packet > 2 * kScanPeriod + kSlack) {
        if (++stale_motion <= 5) {
          ADD_FAILURE() << "motion commanded "
                        << absl::FormatDuration(w.line_read_at - *last_packet)
                        << " after the last LiDAR data, during " << during(w.t)
                        << " (the motor emulator's line read "
                        << absl::FormatDuration(w.t - w.line_read_at) << " before the sample, "
                        << absl::FormatDuration(w.t - wheels_[i - 1].t)
                        << " after the sample before)";
        }
      }
    }
    std::printf(
        "monitor: %zu samples; %zu pauses over %s (longest %s); motor line read at most %s before "
        "a sample of "
        "motion\n",
        wheels_.size(), pauses, absl::FormatDuration(kMonitorPause).c_str(),
        absl::FormatDuration(longest_pause).c_str(), absl::FormatDuration(longest_lag).c_str());
    return stale_motion;
  }

  std::optional<absl::Time> LastPacketBefore(absl::Time t) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    std::optional<absl::Time> last;
    for (size_t i = 1; i < wheels_.size() && wheels_[i].t <= t; ++i) {
      if (wheels_[i].packets_sent != wheels_[i - 1].packets_sent) last = wheels_[i].t;
    }
    return last;
  }

  // The longest the controller was commanded nothing but zero between
  // `from` and `to`.
  absl::Duration LongestStill(absl::Time from, absl::Time to) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) {
    absl::Duration longest, still;
    for (size_t i = 1; i < wheels_.size(); ++i) {
      const WheelSample& w = wheels_[i];
      if (w.t < from || w.t > to) continue;
      still = w.commanded_motion ? absl::ZeroDuration() : still + (w.t - wheels_[i - 1].t);
      longest = std::max(longest, still);
    }
    return longest;
  }

  bool WheelsTurning() {
    legd::MutexLock l(&mu_);
    return !wheels_.empty() && wheels_.back().commanded_motion;
  }

  // Bounded wait until the controller is commanded motion again, re-locking
  // the person if the lock was lost meanwhile (a user would).
  bool WaitForMotion(absl::Duration bound) {
    const absl::Time give_up = absl::Now() + bound;
    while (absl::Now() < give_up) {
      if (WheelsTurning()) return true;
      auto st = client_->GetStatus();
      if (st.ok() && (st->following().lock_state() == v1::LOCK_STATE_LOST ||
                      st->following().lock_state() == v1::LOCK_STATE_UNLOCKED)) {
        (void)client_->LockNearest();
      }
      absl::SleepFor(absl::Milliseconds(50));
    }
    return WheelsTurning();
  }

  // Bounded wait until legd has followed the locked person for a second
  // (re-locking if need be), so that a fault after which following must go
  // on starts from following, not from a lock a previous fault lost.
  bool WaitForSteadyFollowing(absl::Duration bound) {
    const absl::Time give_up = absl::Now() + bound;
    std::optional<absl::Time> since;
    while (absl::Now() < give_up) {
      auto st = client_->GetStatus();
      const v1::LockState lock =
          st.ok() ? st->following().lock_state() : v1::LOCK_STATE_UNSPECIFIED;
      if (lock == v1::LOCK_STATE_LOST || lock == v1::LOCK_STATE_UNLOCKED)
        (void)client_->LockNearest();
      if (lock == v1::LOCK_STATE_LOCKED && WheelsTurning()) {
        if (!since) since = absl::Now();
        if (absl::Now() - *since >= absl::Seconds(1)) return true;
      } else {
        since.reset();
      }
      absl::SleepFor(absl::Milliseconds(50));
    }
    return false;
  }

  // Whether health shows the fault now: the source not RUNNING, or the
  // motors FAILED.
  bool HealthShows(Side side) {
    if (side == Side::kHost) return false;  // nothing to show: legd carries on
    auto st = client_->GetStatus();
    if (!st.ok()) return false;
    for (const auto& c : st->components()) {
      if (side == Side::kLidar && c.name() == "source" && c.state() != v1::COMPONENT_STATE_RUNNING)
        return true;
      if (side == Side::kMotors && c.name() == "motors" && c.state() == v1::COMPONENT_STATE_FAILED)
        return true;
    }
    auto m = testing::ScrapeMetrics(daemon_->metrics_address());
    if (!m.ok()) return false;
    if (side == Side::kLidar)
      return m->count("legd_lidar_connected") && m->at("legd_lidar_connected") == 0;
    return m->count("legd_motor_fault") && m->at("legd_motor_fault") == 1;
  }

  double Metric(const std::string& name) {
    auto m = testing::ScrapeMetrics(daemon_->metrics_address());
    return m.ok() && m->count(name) ? m->at(name) : -1;
  }

  std::vector<Fault> Faults() {
    r2000::R2000Emulator* lidar = lidar_.get();
    roboclaw::RoboClawEmulator* motors = motors_.get();
    const auto lidar_faults = [lidar](auto set) {
      return [lidar, set] {
        r2000::EmulatorFaults f;
        set(&f);
        lidar->SetFaults(f);
      };
    };
    const auto no_lidar_faults = [lidar] { lidar->SetFaults({}); };
    const auto motor_faults = [motors](bool acks, bool crc) {
      return [motors, acks, crc] { motors->SetFaults({acks, crc}); };
    };
    const absl::Duration now_bound = 2 * kScanPeriod;
    const absl::Duration status_bound = 2 * kScanPeriod + kStatusReadBound;
    const absl::Duration ack_bound = 2 * kScanPeriod + kUnansweredCommand;
    return {
        {"lidar_reboot", Side::kLidar, [lidar] { lidar->Reboot(absl::Seconds(2)); }, [] {},
         now_bound},
        {"cable_pull", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->unreachable = true; }), no_lidar_faults,
         now_bound},
        {"watchdog_expiry", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->ignore_watchdog_feeds = true; }),
         no_lidar_faults, now_bound, absl::Milliseconds(1000)},
        {"stalled_stream", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->stall = true; }), no_lidar_faults,
         now_bound},
        {"garbage", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->garbage_probability = 0.3; }),
         no_lidar_faults, now_bound},
        // Headers that lie about the scan legd configured, and scans the
        // sensor marks unusable: dropped, so the wheels stop.
        {"header_frequency_lie", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->header_frequency_mhz = 1; }),
         no_lidar_faults, now_bound},
        {"header_count_lie", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->header_points_delta = 40; }),
         no_lidar_faults, now_bound},
        {"error_flags", Side::kLidar, lidar_faults([](r2000::EmulatorFaults* f) {
           f->status_flags = r2000::kInvalidData | r2000::kDeviceError;
         }),
         no_lidar_faults, now_bound},
        // The sensor's clock stepped far ahead or behind: its stamps feed
        // tracking only, the data stays usable and following goes on.
        {"sensor_clock_ahead", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->timestamp_offset_s = 1000; }),
         no_lidar_faults, now_bound, absl::ZeroDuration(), /*keeps_data=*/true},
        {"sensor_clock_behind", Side::kLidar,
         lidar_faults([](r2000::EmulatorFaults* f) { f->timestamp_offset_s = -3600; }),
         no_lidar_faults, now_bound, absl::ZeroDuration(), /*keeps_data=*/true},
        // legd's wall clock stepped an hour either way (libfaketime; its
        // monotonic clock untouched): following goes on. Takes effect within
        // the second libfaketime caches the offset.
        {"wall_clock_ahead", Side::kHost, [this] { SetWallOffset(absl::Hours(1)); },
         [this] { SetWallOffset(absl::ZeroDuration()); }, now_bound, absl::Seconds(1),
         /*keeps_data=*/true},
        {"wall_clock_behind", Side::kHost, [this] { SetWallOffset(-absl::Hours(1)); },
         [this] { SetWallOffset(absl::ZeroDuration()); }, now_bound, absl::Seconds(1),
         /*keeps_data=*/true},
        {"motors_unplugged", Side::kMotors, [motors] { motors->Unplug(); },
         [motors] { ASSERT_TRUE(motors->Replug().ok()); }, now_bound},
        {"crc_errors", Side::kMotors, motor_faults(false, true), motor_faults(false, false),
         status_bound},
        {"missing_acks", Side::kMotors, motor_faults(true, false), motor_faults(false, false),
         ack_bound},
        {"estop_bit", Side::kMotors, [motors] { motors->SetEStop(true); },
         [motors] { motors->SetEStop(false); }, status_bound},
    };
  }

  // Injects `f`, holds it for `hold` while watching health, clears it and
  // waits for motion.
  FaultRecord Run(const Fault& f, absl::Duration hold) {
    if (f.keeps_data) {
      EXPECT_TRUE(WaitForSteadyFollowing(absl::Seconds(20))) << "following before " << f.name;
    }
    FaultRecord r{
        f.name,      f.side, absl::Now(), absl::Now(), f.detection_bound, f.takes_effect_after,
        f.keeps_data};
    r.resyncs_before = Metric("legd_lidar_resyncs_total");
    r.log_from = daemon_->process().Stderr().size();
    r.injected = absl::Now();
    {
      legd::MutexLock l(&mu_);
      current_fault_ = f.name;
    }
    f.inject();
    // A fault that leaves the data usable is held in effect for 3 s at
    // least: long enough for a stalled loop to show (a watchdog of 1 s
    // expiring, then the data timeout).
    const absl::Time until =
        r.injected +
        (f.keeps_data ? std::max(hold, f.takes_effect_after + absl::Seconds(3)) : hold);
    while (absl::Now() < until) {
      if (!r.health_showed_it && HealthShows(f.side)) r.health_showed_it = true;
      absl::SleepFor(absl::Milliseconds(100));
    }
    r.resyncs_after = Metric("legd_lidar_resyncs_total");
    r.cleared = absl::Now();
    r.log_to = daemon_->process().Stderr().size();
    f.clear();
    r.resumed = WaitForMotion(absl::Seconds(20));
    legd::MutexLock l(&mu_);
    current_fault_.clear();
    return r;
  }

  // Steps legd's wall clock by `offset` from the host's.
  void SetWallOffset(absl::Duration offset) {
    std::ofstream(wall_offset_file_ + ".new")
        << absl::StrFormat("%+d\n", absl::ToInt64Seconds(offset));
    std::filesystem::rename(wall_offset_file_ + ".new", wall_offset_file_);
  }

  std::string dir_;
  std::string wall_offset_file_;
  std::unique_ptr<r2000::R2000Emulator> lidar_;
  std::unique_ptr<roboclaw::RoboClawEmulator> motors_;
  std::unique_ptr<testing::DaemonProcess> daemon_;
  std::unique_ptr<client::LegdClient> client_;
  std::vector<std::thread> threads_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> churn_paused_{false};
  std::atomic<uint64_t> frames_{0}, stream_errors_{0}, churned_{0};
  const absl::Time start_ = absl::Now();
  std::string first_stream_error_ ABSL_GUARDED_BY(mu_);  // to say what failed
  std::string current_fault_ ABSL_GUARDED_BY(mu_);       // being injected now
  legd::Mutex mu_;
  std::vector<WheelSample> wheels_ ABSL_GUARDED_BY(mu_);
  std::vector<SetpointSample> setpoints_ ABSL_GUARDED_BY(mu_);
};

TEST_F(FaultSoakTest, EveryFaultInTurnThenAtRandom) {
  StartMonitor();
  ASSERT_TRUE(WaitForMotion(absl::Seconds(20))) << "legd follows the person before any fault";
  StartClients();
  absl::SleepFor(absl::Seconds(2));

  const std::vector<Fault> faults = Faults();
  std::vector<FaultRecord> records;
  for (const auto& f : faults) records.push_back(Run(f, absl::Milliseconds(2500)));

  // Warm-up done (every fault and recovery path has run once): the baseline.
  churn_paused_ = true;
  absl::SleepFor(absl::Seconds(1));
  const int pid = daemon_->process().pid();
  const size_t rss_start = ResidentKb(pid);
  const size_t fds_start = OpenFds(pid);
  churn_paused_ = false;

  const char* env = std::getenv("LEGD_SOAK_SECONDS");
  const absl::Duration random_phase = absl::Seconds(env != nullptr ? std::atof(env) : 20);
  std::mt19937 rng(7);
  const absl::Time end = absl::Now() + random_phase;
  absl::Time next_trace = absl::Now() + absl::Seconds(60);
  while (absl::Now() < end) {
    const Fault& f = faults[std::uniform_int_distribution<size_t>(0, faults.size() - 1)(rng)];
    records.push_back(
        Run(f, absl::Milliseconds(std::uniform_int_distribution<int>(800, 2500)(rng))));
    if (absl::Now() > next_trace) {
      std::printf("soak: %zu faults, RSS %zu kB\n", records.size(), ResidentKb(pid));
      std::fflush(stdout);
      next_trace += absl::Seconds(60);
    }
  }

  churn_paused_ = true;
  absl::SleepFor(absl::Seconds(1));
  const size_t rss_end = ResidentKb(pid);
  const size_t fds_end = OpenFds(pid);

  // Still alive and answering, still streaming to every subscriber.
  ASSERT_TRUE(daemon_->process().Running()) << daemon_->process().Stderr();
  ASSERT_TRUE(client_->GetStatus().ok());
  const uint64_t frames_before = frames_;
  absl::SleepFor(absl::Seconds(1));
  EXPECT_GT(frames_ - frames_before, 32u * 10) << "every subscriber still gets frames";
  {
    legd::MutexLock l(&mu_);
    const std::string log = daemon_->process().Stderr();
    EXPECT_EQ(stream_errors_.load(), 0u)
        << "the first: " << first_stream_error_ << "\nlegd's log ends:\n"
        << log.substr(log.size() > 6000 ? log.size() - 6000 : 0);
  }
  EXPECT_GT(churned_.load(), 10u);

  stop_ = true;
  for (auto& t : threads_) t.join();
  threads_.clear();

  legd::MutexLock l(&mu_);
  absl::Duration worst_lidar_stop;
  std::map<std::string, absl::Duration> worst_motor_stop;
  // The wheels never turned on stale data.
  EXPECT_EQ(StaleMotionSamples(records), 0);

  for (const auto& r : records) {
    SCOPED_TRACE(r.name);
    EXPECT_TRUE(r.resumed) << "motion resumes after the fault";
    // Shorter random faults may end before legd's own timeouts notice them
    // or its once-a-second LiDAR counters report them.
    const bool long_enough =
        r.cleared - r.injected > r.takes_effect_after + absl::Milliseconds(1500);
    if (r.name == "garbage") {
      if (long_enough) {
        EXPECT_GT(r.resyncs_after, r.resyncs_before) << "resynchronisations counted";
      }
    } else if (r.keeps_data) {
      // Usable data all along: the wheels kept turning through the fault,
      // never still for longer than kLongestStill. A loop of legd's waiting
      // on a wall-clock deadline (the R2000 watchdog feeds, say) stops the
      // data for a second or more; a scan the loaded host delays, for a
      // scan period or two.
      int moving = 0;
      for (const auto& w : wheels_)
        moving +=
            w.t > r.injected + absl::Milliseconds(500) && w.t < r.cleared && w.commanded_motion;
      const absl::Duration longest_still = LongestStill(r.injected, r.cleared);
      if (r.cleared - r.injected > absl::Seconds(1)) {
        std::map<std::string, int> reasons;  // of legd's setpoints meanwhile
        for (const auto& sp : setpoints_) {
          if (sp.t > r.injected && sp.t < r.cleared) ++reasons[v1::LimitReason_Name(sp.reason)];
        }
        std::string why;
        for (const auto& [name, n] : reasons) absl::StrAppend(&why, " ", name, " x", n);
        EXPECT_GT(moving, 0) << "following goes on; legd's setpoints meanwhile:" << why
                             << "; legd logged:\n"
                             << daemon_->process().Stderr().substr(r.log_from,
                                                                   r.log_to - r.log_from);
        EXPECT_LT(longest_still, kLongestStill)
            << "legd's setpoints meanwhile:" << why << "; legd logged:\n"
            << daemon_->process().Stderr().substr(r.log_from, r.log_to - r.log_from);
      }
    } else if (long_enough) {
      EXPECT_TRUE(r.health_showed_it) << "health or metrics show the fault while it lasts";
    }
    if (r.side == Side::kHost) continue;
    if (r.side == Side::kLidar) {
      if (r.name == "garbage" || r.keeps_data) continue;
      // The fault really cut the data (a gap of three scan periods), so the
      // stale-data rule above was exercised; and how soon the wheels got zero.
      std::optional<absl::Time> last;
      absl::Duration to_zero = absl::InfiniteDuration();  // none yet
      bool cut = false;
      for (size_t i = 1; i < wheels_.size() && wheels_[i].t <= r.cleared; ++i) {
        const WheelSample& w = wheels_[i];
        if (w.packets_sent != wheels_[i - 1].packets_sent) {
          last = w.packets_read_at;
          to_zero = absl::InfiniteDuration();
          continue;
        }
        if (w.t < r.injected || !last) continue;
        if (to_zero == absl::InfiniteDuration() && !w.commanded_motion)
          to_zero = w.line_read_at - *last;
        if (w.t - *last > 3 * kScanPeriod) {
          cut = true;
          break;
        }
      }
      if (r.cleared - r.injected > r.takes_effect_after + absl::Milliseconds(500)) {
        EXPECT_TRUE(cut) << "the fault cut the LiDAR data";
      }
      if (cut && to_zero != absl::InfiniteDuration())
        worst_lidar_stop = std::max(worst_lidar_stop, to_zero);
      continue;
    }
    // Motor faults: nothing but zero from the detection bound until the
    // fault has been gone for the clearing time - as the controller received
    // it, or, for an unplugged one that receives nothing, as legd sent it.
    std::vector<std::pair<absl::Time, bool>> commands;  // time, motion
    if (r.name == "motors_unplugged") {
      for (const auto& s : setpoints_) commands.emplace_back(s.t, s.motion);
    } else {
      for (const auto& w : wheels_) commands.emplace_back(w.line_read_at, w.commanded_motion);
    }
    int moving = 0;
    absl::Duration to_zero = absl::InfiniteDuration();  // none yet
    for (const auto& [t, motion] : commands) {
      if (t > r.injected && to_zero == absl::InfiniteDuration() && !motion)
        to_zero = t - r.injected;
      if (t > r.injected + r.detection_bound + kSlack &&
          t < r.cleared + kMotorFaultClear - kSlack && motion) {
        ++moving;
      }
    }
    EXPECT_EQ(moving, 0) << "motion commanded during the fault";
    EXPECT_LE(to_zero, r.detection_bound + kSlack) << "zero within the bound";
    if (to_zero != absl::InfiniteDuration()) {
      worst_motor_stop[r.name] = std::max(worst_motor_stop[r.name], to_zero);
    }
  }

  EXPECT_LT(rss_end, rss_start * 105 / 100)
      << "resident memory after the warm-up: " << rss_start << " kB -> " << rss_end << " kB";
  EXPECT_LE(fds_end, fds_start) << "descriptors: " << fds_start << " -> " << fds_end;
  std::printf(
      "soak: %zu faults, %llu frames streamed, %llu client sessions, RSS %zu -> %zu kB, fds %zu -> "
      "%zu\n",
      records.size(), static_cast<unsigned long long>(frames_.load()),
      static_cast<unsigned long long>(churned_.load()), rss_start, rss_end, fds_start, fds_end);
  std::printf("soak: wheels zero at most %s after the last LiDAR data\n",
              absl::FormatDuration(worst_lidar_stop).c_str());
  for (const auto& [name, d] : worst_motor_stop) {
    std::printf("soak: %s: zero at most %s after the fault\n", name.c_str(),
                absl::FormatDuration(d).c_str());
  }
}

// UDP output losing and reordering datagrams: incomplete scans are dropped,
// so the wheels stop whenever the gaps grow, and never move on stale data.
class UdpFaultSoakTest : public FaultSoakTest {
 protected:
  std::string LidarTransport() const override { return "udp"; }
};

TEST_F(UdpFaultSoakTest, LostAndReorderedDatagrams) {
  StartMonitor();
  ASSERT_TRUE(WaitForMotion(absl::Seconds(20))) << "legd follows the person over UDP";
  const double lost_before = Metric("legd_lidar_lost_packets_total");
  r2000::EmulatorFaults f;
  f.udp_drop_probability = 0.05;
  f.udp_reorder_probability = 0.05;
  lidar_->SetFaults(f);
  absl::SleepFor(absl::Seconds(4));
  f.udp_drop_probability = 0.5;  // most scans lose a datagram
  lidar_->SetFaults(f);
  absl::SleepFor(absl::Seconds(3));
  EXPECT_GT(Metric("legd_lidar_lost_packets_total"), lost_before) << "losses counted";
  lidar_->SetFaults({});
  EXPECT_TRUE(WaitForMotion(absl::Seconds(20))) << "motion resumes once the datagrams arrive";
  ASSERT_TRUE(daemon_->process().Running()) << daemon_->process().Stderr();
  stop_ = true;
  for (auto& t : threads_) t.join();
  threads_.clear();
  legd::MutexLock l(&mu_);
  EXPECT_EQ(StaleMotionSamples(), 0);
}

// A second device at another local address (127.0.0.2) streaming the same
// scene, in legd's configuration, to legd's UDP data port: an impostor. Its
// datagrams are no data. legd follows on the real sensor's data, and when
// the real sensor stalls the wheels stop within two scan periods while the
// impostor goes on sending.
TEST_F(UdpFaultSoakTest, DatagramsFromAnotherAddressAreNoData) {
  StartMonitor();
  ASSERT_TRUE(WaitForMotion(absl::Seconds(20))) << "legd follows the person over UDP";
  const std::vector<sockaddr_in> targets = lidar_->udp_targets();
  ASSERT_EQ(targets.size(), 1u);
  auto scenario = sim::ParseScenario(testing::kPacingScenario, "soak");
  ASSERT_TRUE(scenario.ok()) << scenario.status();
  r2000::R2000Emulator::Options o;
  o.host = "127.0.0.2";
  o.scene = std::make_shared<sim::SimScene>(*scenario, 1);
  auto impostor = r2000::R2000Emulator::Start(o);
  ASSERT_TRUE(impostor.ok()) << impostor.status();
  const auto command = [&](const std::string& name,
                           std::vector<std::pair<std::string, std::string>> args) {
    auto reply = (*impostor)->HandleCommand(name, args);
    EXPECT_EQ(reply.body.value("error_code", -1), 0) << name << ": " << reply.body.dump();
    return reply.body;
  };
  command("set_parameter", {{"scan_frequency", "20"}, {"samples_per_scan", "900"}});
  const auto handle =
      command("request_handle_udp", {{"address", "127.0.0.1"},
                                     {"port", absl::StrCat(ntohs(targets[0].sin_port))},
                                     {"packet_type", "C"},
                                     {"watchdog", "off"}});
  ASSERT_TRUE(handle.contains("handle")) << handle.dump();
  command("start_scanoutput", {{"handle", handle["handle"].get<std::string>()}});
  // Following goes on over the real data meanwhile.
  const absl::Time sending = absl::Now();
  absl::SleepFor(absl::Seconds(2));
  {
    legd::MutexLock l(&mu_);
    EXPECT_LT(LongestStill(sending, absl::Now()), kLongestStill)
        << "the impostor does not disturb following";
  }
  EXPECT_GT((*impostor)->stats().packets_sent, 100u) << "the impostor sends";
  r2000::EmulatorFaults stall;
  stall.stall = true;
  lidar_->SetFaults(stall);
  absl::SleepFor(absl::Seconds(3));
  EXPECT_FALSE(WheelsTurning()) << "the real sensor is silent: no motion";
  lidar_->SetFaults({});
  EXPECT_TRUE(WaitForMotion(absl::Seconds(20))) << "motion resumes once the sensor sends again";
  stop_ = true;
  for (auto& t : threads_) t.join();
  threads_.clear();
  ASSERT_TRUE(daemon_->process().Running()) << daemon_->process().Stderr();
  legd::MutexLock l(&mu_);
  EXPECT_EQ(StaleMotionSamples(), 0);
}

// A flood against the real daemon: connections opening twice their stream
// allowance, oversized and invalid requests by the thousand, while one
// well-behaved subscriber keeps streaming. legd refuses what is over the
// limits, keeps serving, and is back to one subscriber afterwards.
TEST_F(FaultSoakTest, ARequestFloodIsRefusedAndHarmsNoOne) {
  std::atomic<uint64_t> good_frames{0};
  threads_.emplace_back([this, &good_frames] {
    client::LegdClient c(daemon_->grpc_address(), absl::Seconds(5));
    while (!stop_) {
      (void)c.WatchScans(
          {}, [&](const v1::Scan&) { return ++good_frames, !stop_; }, absl::Seconds(30));
    }
  });
  for (int i = 0; i < 100 && good_frames == 0; ++i) absl::SleepFor(absl::Milliseconds(50));
  ASSERT_GT(good_frames.load(), 0u);
  const int pid = daemon_->process().pid();
  const size_t rss_before = ResidentKb(pid);

  constexpr int kConnections = 4, kPerConnection = 128;  // the allowance is 64
  std::atomic<int> refused{0}, accepted{0}, oversized{0}, invalid{0};
  std::vector<std::thread> flood;
  for (int c = 0; c < kConnections; ++c) {
    flood.emplace_back([&] {
      // A channel of its own: one connection.
      grpc::ChannelArguments args;
      args.SetInt("grpc.use_local_subchannel_pool", 1);
      auto channel = grpc::CreateCustomChannel(daemon_->grpc_address(),
                                               grpc::InsecureChannelCredentials(), args);
      auto perception = v1::Perception::NewStub(channel);
      auto following = v1::Following::NewStub(channel);
      std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
      std::vector<std::unique_ptr<grpc::ClientReader<v1::Scan>>> readers;
      for (int i = 0; i < kPerConnection; ++i) {
        contexts.push_back(std::make_unique<grpc::ClientContext>());
        readers.push_back(perception->StreamScans(contexts.back().get(), v1::StreamScansRequest()));
      }
      std::vector<bool> open(readers.size(), false);
      for (size_t i = 0; i < readers.size(); ++i) {
        v1::Scan frame;
        if (readers[i]->Read(&frame)) {
          ++accepted;
          open[i] = true;
        } else if (readers[i]->Finish().error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) {
          ++refused;
        }
      }
      for (int i = 0; i < 250; ++i) {
        grpc::ClientContext big;
        v1::EmergencyStopRequest stop;
        stop.set_reason(std::string(100000, 'x'));  // over server.max_request_bytes
        v1::EmergencyStopResponse resp;
        if (following->EmergencyStop(&big, stop, &resp).error_code() ==
            grpc::StatusCode::RESOURCE_EXHAUSTED) {
          ++oversized;
        }
        grpc::ClientContext bad;
        v1::StreamScansRequest nan;
        nan.set_max_rate_hz(std::nan(""));
        auto r = perception->StreamScans(&bad, nan);
        v1::Scan frame;
        if (!r->Read(&frame) && r->Finish().error_code() == grpc::StatusCode::INVALID_ARGUMENT)
          ++invalid;
      }
      for (size_t i = 0; i < readers.size(); ++i) {
        if (!open[i]) continue;
        contexts[i]->TryCancel();
        (void)readers[i]->Finish();
      }
    });
  }
  for (auto& t : flood) t.join();
  EXPECT_EQ(accepted.load(), kConnections * 64);
  EXPECT_EQ(refused.load(), kConnections * (kPerConnection - 64));
  EXPECT_EQ(oversized.load(), kConnections * 250);
  EXPECT_EQ(invalid.load(), kConnections * 250);

  // The well-behaved subscriber kept getting scans throughout and after.
  const uint64_t before = good_frames;
  absl::SleepFor(absl::Seconds(1));
  EXPECT_GE(good_frames - before, 10u) << "20 Hz scans still reach the good subscriber";
  // Everything the flood opened is gone again (bounded wait: cancellations
  // reach the server asynchronously).
  uint32_t subscribers = 0;
  for (int i = 0; i < 100; ++i) {
    auto st = client_->GetStatus();
    ASSERT_TRUE(st.ok()) << st.status();
    subscribers = 0;
    for (const auto& s : st->streams()) subscribers += s.subscribers();
    if (subscribers == 1) break;
    absl::SleepFor(absl::Milliseconds(50));
  }
  EXPECT_EQ(subscribers, 1u);
  // The emergency stops the flood sent (in vain: over the size limit) did
  // not latch.
  auto st = client_->GetStatus();
  ASSERT_TRUE(st.ok());
  EXPECT_FALSE(st->following().emergency_stop());
  std::printf(
      "flood: %d streams accepted, %d refused, %d oversized and %d invalid requests refused; RSS "
      "%zu -> %zu kB\n",
      accepted.load(), refused.load(), oversized.load(), invalid.load(), rss_before,
      ResidentKb(pid));
}

}  // namespace
}  // namespace legd
