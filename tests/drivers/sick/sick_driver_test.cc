// The SICK driver against the emulator over loopback: both dialects and
// three models, every fault of the emulator, a reboot and a stall mid-
// stream, the device's error status, a refused login and the wrong
// dialect, and time on the injected clock.

#include "drivers/sick/sick_driver.h"

#include <cmath>
#include <functional>

#include "base/mutex.h"
#include "drivers/sick/emulator/sick_emulator.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/slow_callback.h"

namespace legd::sick {
namespace {

constexpr absl::Duration kWait = absl::Seconds(10);

class DriverHarness {
 public:
  explicit DriverHarness(Dialect dialect = Dialect::kColaB, SickModel model = Tim571Model(),
                         SickEmulatorFaults faults = {}) {
    SickEmulator::Options eo;
    eo.dialect = dialect;
    eo.model = model;
    eo.faults = faults;
    auto e = SickEmulator::Start(eo);
    EXPECT_TRUE(e.ok()) << e.status();
    emu = std::move(*e);
    this->model = model;
    options.host = "127.0.0.1";
    options.port = emu->port();
    options.dialect = dialect;
    options.answer_timeout = absl::Milliseconds(500);
    options.data_timeout = absl::Milliseconds(400);
    options.backoff_initial = absl::Milliseconds(50);
    options.backoff_max = absl::Milliseconds(200);
  }
  ~DriverHarness() {
    if (driver) driver->Stop();
  }

  void Start() {
    driver = std::make_unique<SickDriver>(
        options, clock,
        [this](LaserScan s, MonoTime arrival) {
          {
            legd::MutexLock l(&mu);
            scans.push_back(std::move(s));
            arrivals.push_back(arrival);
          }
          if (on_scan) on_scan();
          legd::MutexLock l(&mu);
          returned_at.push_back(RealClock::SteadyNow());
        },
        nullptr);
    ASSERT_TRUE(driver->Start().ok());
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
  // Until the latest session error says `text`.
  bool WaitForError(const std::string& text) {
    return WaitForState(
        [&](const SickDriver::State& s) { return s.last_error.find(text) != std::string::npos; });
  }
  size_t count() {
    legd::MutexLock l(&mu);
    return scans.size();
  }
  // The static room: the wall straight ahead at 7 m, on the beam nearest
  // SICK 90°.
  void ExpectSceneInEveryScan() {
    legd::MutexLock l(&mu);
    const size_t ahead =
        static_cast<size_t>(std::lround((900000.0 - model.start_angle) / model.angular_step));
    for (const auto& s : scans) {
      ASSERT_EQ(s.ranges_m.size(), model.points);
      EXPECT_NEAR(s.BeamAngle(ahead), 0.0, 0.005);
      EXPECT_NEAR(s.ranges_m[ahead], 7.0, 0.01);
      EXPECT_EQ(s.intensities.size(), model.points);
      EXPECT_EQ(s.beam_time_offset_s.size(), model.points);
    }
  }

  std::unique_ptr<SickEmulator> emu;
  SickModel model;
  SickOptions options;
  RealClock real_clock;
  const Clock* clock = &real_clock;
  std::unique_ptr<SickDriver> driver;
  legd::Mutex mu;
  std::vector<LaserScan> scans ABSL_GUARDED_BY(mu);
  std::vector<MonoTime> arrivals ABSL_GUARDED_BY(mu);
  std::function<void()> on_scan;  // run in the callback, on the driver's thread
  std::vector<MonoTime> returned_at ABSL_GUARDED_BY(mu);  // as each callback returned
};

struct Case {
  const char* name;
  Dialect dialect;
  SickModel (*model)();
  SickEmulatorFaults faults;
};

class SickDriverStreamTest : public ::testing::TestWithParam<Case> {};

TEST_P(SickDriverStreamTest, StreamsWholeCorrectScans) {
  const Case& c = GetParam();
  DriverHarness h(c.dialect, c.model(), c.faults);
  h.Start();
  ASSERT_TRUE(h.WaitForScans(15)) << h.driver->state().last_error;
  h.driver->Stop();
  h.ExpectSceneInEveryScan();
  const SickDriver::State s = h.driver->state();
  EXPECT_EQ(s.phase, SickDriver::Phase::kStopped);
  EXPECT_NE(s.device.find(h.model.device_type), std::string::npos) << s.device;
  EXPECT_EQ(s.stream.error_scans, 0u);
  if (c.faults.garbage_probability > 0) {
    EXPECT_GT(s.stream.resyncs, 0u);
  }
  if (c.faults.bad_checksum_probability > 0) {
    EXPECT_GT(s.stream.bad_checksums, 0u);
  }
  if (c.faults.drop_probability > 0 || c.faults.bad_checksum_probability > 0) {
    EXPECT_GT(s.stream.lost_scans, 0u) << "gaps in the telegram counter";
  }
  EXPECT_EQ(s.sessions, 1u) << s.last_error;
}

SickEmulatorFaults Faults(void (*set)(SickEmulatorFaults*)) {
  SickEmulatorFaults f;
  set(&f);
  return f;
}

INSTANTIATE_TEST_SUITE_P(
    AllModes, SickDriverStreamTest,
    ::testing::Values(Case{"cola_b_tim571", Dialect::kColaB, Tim571Model, {}},
                      Case{"cola_a_tim571", Dialect::kColaA, Tim571Model, {}},
                      Case{"cola_b_lms111", Dialect::kColaB, Lms111Model, {}},
                      Case{"cola_a_lms511", Dialect::kColaA, Lms511Model, {}},
                      Case{"cola_b_split_garbage", Dialect::kColaB, Lms111Model,
                           Faults([](SickEmulatorFaults* f) {
                             f->split_writes = true, f->garbage_probability = 0.3;
                           })},
                      Case{"cola_a_split_garbage", Dialect::kColaA, Lms111Model,
                           Faults([](SickEmulatorFaults* f) {
                             f->split_writes = true, f->garbage_probability = 0.3;
                           })},
                      Case{
                          "cola_b_bad_checksums", Dialect::kColaB, Lms111Model,
                          Faults([](SickEmulatorFaults* f) { f->bad_checksum_probability = 0.2; })},
                      Case{"cola_b_drops", Dialect::kColaB, Lms111Model,
                           Faults([](SickEmulatorFaults* f) { f->drop_probability = 0.2; })}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(SickDriverTest, ReconnectsAfterAReboot) {
  DriverHarness h(Dialect::kColaB, Lms111Model());
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.emu->Reboot(absl::Milliseconds(300));
  ASSERT_TRUE(h.WaitForState([](const SickDriver::State& s) { return s.sessions >= 2; }));
  const size_t before = h.count();
  ASSERT_TRUE(h.WaitForScans(before + 10)) << h.driver->state().last_error;
  EXPECT_EQ(h.driver->state().phase, SickDriver::Phase::kStreaming);
  EXPECT_GE(h.emu->stats().connections, 2u);
}

TEST(SickDriverTest, AStalledStreamIsRestarted) {
  DriverHarness h(Dialect::kColaA, Lms111Model());
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  SickEmulatorFaults stall;
  stall.stall = true;
  h.emu->SetFaults(stall);
  ASSERT_TRUE(h.WaitForState([](const SickDriver::State& s) { return s.sessions >= 2; }));
  EXPECT_NE(h.driver->state().last_error.find("no scan for"), std::string::npos)
      << h.driver->state().last_error;
  // Stalled, the next session gets no answer either.
  ASSERT_TRUE(h.WaitForError("no answer to"));
  h.emu->SetFaults({});
  const size_t before = h.count();
  ASSERT_TRUE(h.WaitForScans(before + 10));
  EXPECT_EQ(h.driver->state().phase, SickDriver::Phase::kStreaming);
}

TEST(SickDriverTest, AnErrorStatusDropsScans) {
  DriverHarness h(Dialect::kColaB, Lms111Model());
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  SickEmulatorFaults error;
  error.device_error = true;
  h.emu->SetFaults(error);
  // The streaming session drops the scans, times out, and the next one
  // finds SCdevicestate 2.
  ASSERT_TRUE(h.WaitForError("error state")) << h.driver->state().last_error;
  const SickDriver::State s = h.driver->state();
  EXPECT_GT(s.stream.error_scans, 0u);
  EXPECT_EQ(s.device_status, "00 01");
  const size_t during = h.count();
  absl::SleepFor(absl::Milliseconds(200));
  EXPECT_EQ(h.count(), during) << "no scan while the device reports an error";
  h.emu->SetFaults({});
  ASSERT_TRUE(h.WaitForScans(during + 5));
}

TEST(SickDriverTest, ARefusedLoginIsReportedAndNoLoginStreams) {
  SickEmulatorFaults refuse;
  refuse.refuse_login = true;
  DriverHarness h(Dialect::kColaB, Lms111Model(), refuse);
  h.Start();
  ASSERT_TRUE(h.WaitForError("SetAccessMode level 3 refused")) << h.driver->state().last_error;
  EXPECT_EQ(h.count(), 0u);
  h.driver->Stop();
  // A TiM streams without a login (uos/sick_tim does so).
  DriverHarness without(Dialect::kColaB, Lms111Model(), refuse);
  without.options.login_level = 0;
  without.Start();
  ASSERT_TRUE(without.WaitForScans(5)) << without.driver->state().last_error;
}

TEST(SickDriverTest, TheWrongDialectTimesOut) {
  DriverHarness h(Dialect::kColaB, Lms111Model());
  h.options.dialect = Dialect::kColaA;
  h.Start();
  ASSERT_TRUE(h.WaitForError("wrong dialect?")) << h.driver->state().last_error;
  EXPECT_EQ(h.count(), 0u);
}

TEST(SickDriverTest, InvalidOptionsDoNotStart) {
  DriverHarness h;
  h.options.range_max_m = std::nan("");
  SickDriver d(
      h.options, h.clock, [](LaserScan, MonoTime) {}, nullptr);
  EXPECT_TRUE(absl::IsInvalidArgument(d.Start()));
}

TEST(SickDriverTest, ADeviceClockAcrossItsWrapKeepsScansInOrder) {
  SickEmulatorFaults f;
  // The device's counter 0.3 s before it wraps at 2^32 µs.
  f.timestamp_offset_us = (int64_t{1} << 32) - 300'000;
  DriverHarness h(Dialect::kColaB, Lms111Model(), f);  // 50 Hz
  h.Start();
  ASSERT_TRUE(h.WaitForScans(40));
  h.driver->Stop();
  legd::MutexLock l(&h.mu);
  for (size_t i = 1; i < h.scans.size(); ++i) {
    const absl::Duration step = h.scans[i].acquisition_time - h.scans[i - 1].acquisition_time;
    // Device times 20 ms apart, mapped: never backwards, never a wrap's
    // 71 min. (Two scans that arrive in one read can share a stamp: the
    // later one shows the earlier one's delay was smaller, as with the
    // R2000's SensorClock.)
    EXPECT_GE(step, absl::ZeroDuration()) << i;
    EXPECT_LT(step, absl::Seconds(1)) << i;
  }
  EXPECT_GT(h.scans.back().acquisition_time - h.scans.front().acquisition_time,
            absl::Milliseconds(500));
}

// The pipeline (here a callback that sleeps) takes longer than a scan
// period now and then: the scan that came meanwhile is dated no later than
// it arrived, not when the reader got round to it.
TEST(SickDriverTest, BytesThatWaitedForTheCallbackAreDatedNoLaterThanTheyArrived) {
  DriverHarness h;
  // A TiM571 scans every 66.7 ms; the pause leaves room for a late
  // emulator on a loaded machine and stays within the 400 ms data timeout.
  h.on_scan = testing::SlowEvery(10, absl::Milliseconds(250));
  h.Start();
  ASSERT_TRUE(h.WaitForScans(45)) << h.driver->state().last_error;
  h.driver->Stop();
  legd::MutexLock l(&h.mu);
  testing::ExpectDatedBeforeTheSlowCallsReturned(h.arrivals, h.returned_at, 10);
}

TEST(SickDriverTest, TimeoutsAndArrivalsRunOnTheInjectedClock) {
  testing::FakeClock fake;
  DriverHarness h(Dialect::kColaB, Lms111Model());
  h.clock = &fake;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  {
    legd::MutexLock l(&h.mu);
    for (MonoTime a : h.arrivals)
      EXPECT_EQ(a, fake.Monotonic()) << "stamped with the injected clock";
  }
  SickEmulatorFaults stall;
  stall.stall = true;
  h.emu->SetFaults(stall);
  // The fake clock stands still: however long the stream stalls in real
  // time, the data timeout has not passed on it.
  absl::SleepFor(absl::Milliseconds(600));
  EXPECT_EQ(h.driver->state().sessions, 1u);
  fake.Advance(absl::Seconds(1));
  ASSERT_TRUE(h.WaitForState([](const SickDriver::State& s) { return s.sessions >= 2; }));
  EXPECT_NE(h.driver->state().last_error.find("no scan for 1s"), std::string::npos)
      << h.driver->state().last_error;
  // The next session's request may have gone to the stalled device, which
  // never answers it: its deadline too passes only on the injected clock.
  h.emu->SetFaults({});
  fake.Advance(absl::Seconds(1));
  const size_t before = h.count();
  ASSERT_TRUE(h.WaitForScans(before + 5)) << h.driver->state().last_error;
}

}  // namespace
}  // namespace legd::sick
