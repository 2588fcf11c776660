// The live driver against the emulator over loopback: MD and ME, both
// models, every fault, a stall, a reboot, a dropped connection, the error
// budget, the clock's wrap, and time on the injected clock. Every wait is
// bounded; none of them is what a test asserts.

#include "drivers/hokuyo/hokuyo_driver.h"

#include <cmath>
#include <functional>

#include "base/mutex.h"
#include "drivers/hokuyo/emulator/hokuyo_emulator.h"
#include "drivers/net/socket.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/slow_callback.h"

namespace legd::hokuyo {
namespace {

constexpr absl::Duration kWait = absl::Seconds(10);

class DriverHarness {
 public:
  explicit DriverHarness(HokuyoFaults faults = {}, HokuyoModel model = HokuyoModel::kUst10lx) {
    HokuyoEmulator::Options eo;
    eo.faults = faults;
    eo.model = model;
    auto e = HokuyoEmulator::Start(eo);
    EXPECT_TRUE(e.ok()) << e.status();
    emu = std::move(*e);
    options.host = "127.0.0.1";
    options.port = emu->port();
    options.backoff_initial = absl::Milliseconds(50);
    options.backoff_max = absl::Milliseconds(200);
  }
  ~DriverHarness() {
    if (driver) driver->Stop();
  }

  void Start() {
    auto d = HokuyoDriver::Create(
        options, clock,
        [this](LaserScan s, MonoTime arrival) {
          if (on_scan) on_scan();
          const MonoTime returned = clock->Monotonic();
          legd::MutexLock l(&mu);
          scans.push_back(std::move(s));
          arrivals.push_back(arrival);
          returned_at.push_back(returned);
        },
        nullptr);
    ASSERT_TRUE(d.ok()) << d.status();
    driver = std::move(*d);
    driver->Start();
  }
  bool WaitForScans(size_t n) {
    legd::MutexLock l(&mu);
    const auto enough = [&] { return scans.size() >= n; };
    return mu.AwaitWithTimeout(absl::Condition(&enough), kWait);
  }
  template <typename Pred>
  bool WaitForState(Pred pred) {
    for (absl::Time end = absl::Now() + kWait; absl::Now() < end;
         absl::SleepFor(absl::Milliseconds(10))) {
      if (pred(driver->state())) return true;
    }
    return false;
  }
  bool WaitForSessions(uint64_t n) {
    return WaitForState([n](const HokuyoDriver::State& s) { return s.sessions >= n; });
  }
  size_t count() {
    legd::MutexLock l(&mu);
    return scans.size();
  }
  // Streaming again after a fault: `more` scans beyond what came so far.
  bool Recovers(size_t more = 10) { return WaitForScans(count() + more); }
  // The static room: the wall straight ahead at 7 m (step 540).
  void ExpectSceneInEveryScan(size_t beams = 1081, size_t ahead = 540) {
    legd::MutexLock l(&mu);
    for (const auto& s : scans) {
      ASSERT_EQ(s.ranges_m.size(), beams);
      EXPECT_NEAR(s.BeamAngle(ahead), 0, 1e-9);
      EXPECT_NEAR(s.ranges_m[ahead], 7.0, 0.002);
    }
  }

  std::unique_ptr<HokuyoEmulator> emu;
  HokuyoOptions options;
  RealClock real_clock;
  const Clock* clock = &real_clock;
  std::function<void()> on_scan;  // runs in the driver's scan callback
  std::unique_ptr<HokuyoDriver> driver;
  legd::Mutex mu;
  std::vector<LaserScan> scans ABSL_GUARDED_BY(mu);
  std::vector<MonoTime> arrivals ABSL_GUARDED_BY(mu);     // as the driver stamped them
  std::vector<MonoTime> returned_at ABSL_GUARDED_BY(mu);  // the clock as each callback returned
};

struct FaultCase {
  const char* name;
  HokuyoFaults faults;
  bool intensities = false;
  HokuyoModel model = HokuyoModel::kUst10lx;
};

HokuyoFaults Faults(void (*set)(HokuyoFaults*)) {
  HokuyoFaults f;
  set(&f);
  return f;
}

class HokuyoDriverFaultTest : public ::testing::TestWithParam<FaultCase> {};

TEST_P(HokuyoDriverFaultTest, StreamsWholeCorrectScansInOneSession) {
  DriverHarness h(GetParam().faults, GetParam().model);
  h.options.intensities = GetParam().intensities;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(30)) << h.driver->state().last_error;
  h.driver->Stop();
  h.ExpectSceneInEveryScan();
  const HokuyoDriver::State s = h.driver->state();
  EXPECT_EQ(s.phase, HokuyoDriver::Phase::kStopped);
  EXPECT_EQ(s.sessions, 1u) << s.last_error;
  EXPECT_EQ(s.stream.errors(), 0u) << s.last_reply_error;
  EXPECT_EQ(s.parameters.model,
            GetParam().model == HokuyoModel::kUst10lx ? "UST-10LX" : "UTM-30LX-EW");
  EXPECT_NE(s.device.find(s.parameters.model), std::string::npos) << s.device;
  EXPECT_EQ(s.sensor_status, "Stable 000 no error.");
  if (GetParam().faults.garbage_probability > 0) {
    EXPECT_GT(s.stream.resyncs + s.stream.junk_blocks, 0u);
  }
  legd::MutexLock l(&h.mu);
  for (size_t i = 0; i < h.scans.size(); ++i) {
    EXPECT_EQ(h.scans[i].intensities.size(), GetParam().intensities ? 1081u : 0u);
    EXPECT_EQ(h.scans[i].sequence, i);
    if (i > 0) {
      EXPECT_GT(h.scans[i].acquisition_time, h.scans[i - 1].acquisition_time) << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllModes, HokuyoDriverFaultTest,
    ::testing::Values(FaultCase{"md", {}}, FaultCase{"me", {}, true},
                      FaultCase{"utm_30lx_ew", {}, false, HokuyoModel::kUtm30lxEw},
                      FaultCase{"split", Faults([](HokuyoFaults* f) { f->split_writes = true; })},
                      FaultCase{"garbage", Faults([](HokuyoFaults* f) {
                                  f->garbage_probability = 0.3;
                                  f->split_writes = true;
                                }),
                                true}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

TEST(HokuyoDriverTest, ASubRangeWithAClusterHasItsAngles) {
  DriverHarness h;
  h.options.intensities = true;
  h.options.start_step = 180;  // −90°
  h.options.end_step = 900;    // +90°
  h.options.cluster = 2;       // 361 values, 0.5° apart
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5)) << h.driver->state().last_error;
  h.driver->Stop();
  h.ExpectSceneInEveryScan(361, 180);
  legd::MutexLock l(&h.mu);
  EXPECT_NEAR(h.scans[0].angle_min_rad, -M_PI / 2, 1e-12);
  EXPECT_NEAR(h.scans[0].angle_increment_rad, M_PI / 360, 1e-12);
}

TEST(HokuyoDriverTest, StepsTheSensorCannotScanAreReported) {
  DriverHarness h;
  h.options.end_step = 1200;  // AMAX is 1080
  h.Start();
  ASSERT_TRUE(h.WaitForState([](const HokuyoDriver::State& s) {
    return s.last_error.find("outside this sensor's 0..1080") != std::string::npos;
  })) << h.driver->state().last_error;
  EXPECT_EQ(h.count(), 0u);
}

TEST(HokuyoDriverTest, AStalledStreamIsRestarted) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.emu->SetFaults(Faults([](HokuyoFaults* f) { f->stall = true; }));
  ASSERT_TRUE(h.WaitForSessions(2));
  EXPECT_NE(h.driver->state().last_error.find("no complete scan"), std::string::npos)
      << h.driver->state().last_error;
  h.emu->SetFaults({});
  ASSERT_TRUE(h.Recovers()) << h.driver->state().last_error;
  EXPECT_EQ(h.driver->state().phase, HokuyoDriver::Phase::kStreaming);
}

TEST(HokuyoDriverTest, ARebootMidStreamIsRidden) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.emu->Reboot(absl::Milliseconds(700));
  ASSERT_TRUE(h.WaitForSessions(2));
  ASSERT_TRUE(h.Recovers()) << h.driver->state().last_error;
  EXPECT_FALSE(h.driver->state().last_error.empty());
  EXPECT_GE(h.emu->stats().connections, 2u);
}

// The emulator keeps streaming when its client goes (a choice, §C10 ✘):
// the new session's QT must drain the scans still in flight.
TEST(HokuyoDriverTest, ADroppedConnectionIsReopenedAndTheOldStreamDrained) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.emu->CloseConnection();
  ASSERT_TRUE(h.WaitForSessions(2));
  ASSERT_TRUE(h.Recovers()) << h.driver->state().last_error;
  EXPECT_NE(h.driver->state().last_error.find("closed"), std::string::npos)
      << h.driver->state().last_error;
  h.driver->Stop();
  h.ExpectSceneInEveryScan();
}

// A previous client left the sensor in time-adjust mode: QT is refused
// with 0E, and the driver leaves it with TM2 first (§C2, §C10 step 1).
TEST(HokuyoDriverTest, ASensorLeftInTimeAdjustModeIsTakenOutOfIt) {
  DriverHarness h;
  ASSERT_NE(h.emu->HandleCommand("TM0").find("\n00P\n"), std::string::npos);
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5)) << h.driver->state().last_error;
  EXPECT_EQ(h.driver->state().sessions, 1u) << h.driver->state().last_error;
}

// A previous client left another stream running: its scans arrive before
// QT's reply and are skipped, never taken for the driver's (§C11.4).
TEST(HokuyoDriverTest, AStreamLeftRunningIsStoppedAndItsScansSkipped) {
  DriverHarness h;
  ASSERT_NE(h.emu->HandleCommand("ME0100090003000").find("\n00P\n"), std::string::npos);
  auto other = net::ConnectTcp("127.0.0.1", h.emu->port(), absl::Seconds(2));  // where its scans go
  ASSERT_TRUE(other.ok());
  for (absl::Time end = absl::Now() + kWait; h.emu->stats().scans_sent < 3 && absl::Now() < end;) {
    absl::SleepFor(absl::Milliseconds(5));  // until it streams to that client
  }
  ASSERT_GE(h.emu->stats().scans_sent, 3u);
  h.Start();
  ASSERT_TRUE(h.WaitForScans(10)) << h.driver->state().last_error;
  h.driver->Stop();
  h.ExpectSceneInEveryScan();
  EXPECT_EQ(h.driver->state().sessions, 1u) << h.driver->state().last_error;
}

struct BudgetCase {
  const char* name;
  HokuyoFaults faults;
  const char* reply_error;
};

class HokuyoDriverBudgetTest : public ::testing::TestWithParam<BudgetCase> {};

// Refused scan replies are counted and dropped; past the budget the
// connection is reopened; the scans published are all correct.
TEST_P(HokuyoDriverBudgetTest, RefusedRepliesSpendTheBudgetThenReconnect) {
  DriverHarness h(GetParam().faults);
  h.Start();
  ASSERT_TRUE(h.WaitForState([](const HokuyoDriver::State& s) {
    return s.sessions >= 2 && s.scans >= 5;
  })) << h.driver->state().last_error;
  const HokuyoDriver::State s = h.driver->state();
  EXPECT_NE(s.last_error.find("scan replies refused"), std::string::npos) << s.last_error;
  EXPECT_NE(s.last_reply_error.find(GetParam().reply_error), std::string::npos)
      << s.last_reply_error;
  EXPECT_GT(s.stream.errors(), 4u);
  h.driver->Stop();
  h.ExpectSceneInEveryScan();
}

INSTANTIATE_TEST_SUITE_P(
    Faults, HokuyoDriverBudgetTest,
    ::testing::Values(BudgetCase{"bad_checksum",
                                 Faults([](HokuyoFaults* f) { f->bad_checksum_probability = 0.5; }),
                                 "bad checksum"},
                      BudgetCase{"error_status",
                                 Faults([](HokuyoFaults* f) { f->error_status_probability = 0.5; }),
                                 "status 50"}),
    [](const ::testing::TestParamInfo<BudgetCase>& i) { return std::string(i.param.name); });

TEST(HokuyoDriverTest, WithinTheBudgetRefusalsAreOnlyCounted) {
  DriverHarness h(Faults([](HokuyoFaults* f) { f->bad_checksum_probability = 0.2; }));
  h.options.error_limit = 10000;
  h.Start();
  ASSERT_TRUE(
      h.WaitForState([](const HokuyoDriver::State& s) { return s.stream.bad_replies >= 3; }));
  ASSERT_TRUE(h.Recovers(5));
  EXPECT_EQ(h.driver->state().sessions, 1u) << h.driver->state().last_error;
}

// Refusals far apart are forgotten: the count starts over once
// error_window passes without one, so a sensor with an occasional bad
// reply keeps its session.
TEST(HokuyoDriverTest, RefusalsFarApartAreForgotten) {
  DriverHarness h(Faults([](HokuyoFaults* f) { f->bad_checksum_probability = 0.05; }));
  h.options.error_window = absl::Milliseconds(100);  // four scan periods
  h.Start();
  ASSERT_TRUE(
      h.WaitForState([](const HokuyoDriver::State& s) { return s.stream.bad_replies >= 6; }));
  EXPECT_EQ(h.driver->state().sessions, 1u) << h.driver->state().last_error;
}

// Every tenth scan the callback (the pipeline, on the reader's thread)
// takes 80 ms, three scan periods, while the next scan's bytes wait in the
// socket. That scan is dated no later than the slow callback's end: it
// arrived after the socket was last seen empty, not when the reader got
// back to it.
TEST(HokuyoDriverTest, BytesThatWaitedForTheCallbackAreDatedNoLaterThanTheyArrived) {
  DriverHarness h;
  h.on_scan = testing::SlowEvery(10, absl::Milliseconds(80));  // scans come every 25 ms
  h.Start();
  ASSERT_TRUE(h.WaitForScans(45)) << h.driver->state().last_error;
  h.driver->Stop();
  legd::MutexLock l(&h.mu);
  testing::ExpectDatedBeforeTheSlowCallsReturned(h.arrivals, h.returned_at, 10);
}

// The sensor's clock starts half a second before its 24-bit wrap: the
// stamps go on rising by about a scan period, no reset is seen.
TEST(HokuyoDriverTest, TheSensorClockWrapsWithoutAJump) {
  DriverHarness h(Faults([](HokuyoFaults* f) { f->timestamp_offset_ms = 0xFFFFFF - 500; }));
  h.options.reset_on_connect = false;  // RS would zero the clock before MD
  h.Start();
  ASSERT_TRUE(h.WaitForScans(60)) << h.driver->state().last_error;
  h.driver->Stop();
  const HokuyoDriver::State s = h.driver->state();
  EXPECT_EQ(s.stream.clock_resets, 0u);
  EXPECT_EQ(s.sessions, 1u) << s.last_error;
  legd::MutexLock l(&h.mu);
  for (size_t i = 1; i < h.scans.size(); ++i) {
    const absl::Duration step = h.scans[i].acquisition_time - h.scans[i - 1].acquisition_time;
    EXPECT_GT(step, absl::ZeroDuration()) << i;
    EXPECT_LT(step, absl::Milliseconds(200)) << i;
  }
}

// Timeouts run on the injected clock's monotonic reading: a stalled stream
// times out when the fake clock says so, by the fake clock's measure.
TEST(HokuyoDriverTest, TheDataTimeoutRunsOnTheInjectedMonotonicClock) {
  legd::testing::FakeClock fake;
  DriverHarness h;
  h.clock = &fake;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.emu->SetFaults(Faults([](HokuyoFaults* f) { f->stall = true; }));
  fake.StepWall(absl::Hours(1));  // the wall clock alone is no time passing
  // A scan still in flight when the stall began may arrive after a step,
  // so the fake clock is stepped until the session ends.
  for (absl::Time end = absl::Now() + kWait; h.driver->state().sessions < 2 && absl::Now() < end;) {
    fake.Advance(absl::Milliseconds(500));
    absl::SleepFor(absl::Milliseconds(50));
  }
  ASSERT_TRUE(h.WaitForSessions(2));
  const std::string error = h.driver->state().last_error;
  EXPECT_NE(error.find("no complete scan for"), std::string::npos) << error;
  EXPECT_EQ(error.find("no complete scan for 0."), std::string::npos)
      << "not by the fake clock: " << error;
  legd::MutexLock l(&h.mu);
  for (const MonoTime& a : h.arrivals) {
    EXPECT_EQ((a - MonoTime::FromEpoch(absl::Hours(1000))) % absl::Milliseconds(500),
              absl::ZeroDuration())
        << "not the fake's reading";
  }
}

TEST(HokuyoDriverTest, AnAbsentSensorIsReportedAndStopIsPrompt) {
  DriverHarness h;
  uint16_t port = 0;
  {
    auto fd = net::ListenTcp("127.0.0.1", 0);
    ASSERT_TRUE(fd.ok());
    port = *net::LocalPort(fd->get());
  }  // closed: nothing listens there now
  h.options.port = port;
  h.Start();
  ASSERT_TRUE(h.WaitForState([](const HokuyoDriver::State& s) {
    return s.phase == HokuyoDriver::Phase::kReconnecting && s.sessions >= 2;
  }));
  EXPECT_FALSE(h.driver->state().last_error.empty());
  h.driver->Stop();
  EXPECT_EQ(h.driver->state().phase, HokuyoDriver::Phase::kStopped);
}

TEST(HokuyoDriverTest, OptionsOutOfRangeAreRefused) {
  HokuyoOptions o;
  o.host = "127.0.0.1";
  o.cluster = 100;
  RealClock clock;
  auto d = HokuyoDriver::Create(
      o, &clock, [](LaserScan, MonoTime) {}, nullptr);
  EXPECT_EQ(d.status().code(), absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace legd::hokuyo
