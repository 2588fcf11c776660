// The live driver against the emulator over loopback: TCP and UDP, every
// fault mode, watchdog expiry, a reboot mid-stream, a full device, device
// errors, a sensor reconfigured behind the driver's back, datagrams from
// another address, time on the injected clock - and no handle left open
// afterwards.

#include "drivers/r2000/r2000_driver.h"

#include <sys/socket.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#include "absl/strings/match.h"
#include "base/mutex.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/emulator/packet_generator.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "drivers/r2000/pfsdp_client.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/slow_callback.h"

namespace legd::r2000 {
namespace {

constexpr absl::Duration kWait = absl::Seconds(10);

class DriverHarness {
 public:
  explicit DriverHarness(EmulatorFaults faults = {}) {
    R2000Emulator::Options eo;
    eo.faults = faults;
    auto e = R2000Emulator::Start(eo);
    EXPECT_TRUE(e.ok()) << e.status();
    emu = std::move(*e);
    options.host = "127.0.0.1";
    options.http_port = emu->http_port();
    options.scan_frequency_hz = 40;
    options.samples_per_scan = 5040;
    options.data_timeout = absl::Milliseconds(400);
    options.backoff_initial = absl::Milliseconds(50);
    options.backoff_max = absl::Milliseconds(200);
  }
  ~DriverHarness() {
    if (driver) driver->Stop();
    if (emu) {
      EXPECT_EQ(emu->open_handles(), 0) << "the driver leaked a handle";
    }
  }

  void Start() {
    driver = std::make_unique<R2000Driver>(
        options, clock, std::make_unique<CurlHttpClient>(),
        [this](LaserScan s, MonoTime arrival, double /*decode_s*/) {
          const MonoTime called = clock->Monotonic();
          if (on_scan) on_scan();
          const MonoTime returned = clock->Monotonic();
          legd::MutexLock l(&mu);
          scans.push_back(std::move(s));
          arrivals.push_back(arrival);
          called_at.push_back(called);
          returned_at.push_back(returned);
        },
        nullptr);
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
  size_t count() {
    legd::MutexLock l(&mu);
    return scans.size();
  }
  // The emulator keeps its connections open and sends nothing.
  void Stall() {
    EmulatorFaults stall;
    stall.stall = true;
    emu->SetFaults(stall);
  }
  // The static scene: the wall straight ahead at 7 m, beam 2520 of 5040.
  void ExpectSceneInEveryScan() {
    legd::MutexLock l(&mu);
    for (const auto& s : scans) {
      ASSERT_EQ(s.ranges_m.size(), 5040u);
      EXPECT_NEAR(s.angle_min_rad, -M_PI, 1e-6);
      EXPECT_NEAR(s.ranges_m[2520], 7.0, 0.002);
    }
  }

  std::unique_ptr<R2000Emulator> emu;
  R2000Options options;
  RealClock real_clock;
  const Clock* clock = &real_clock;
  std::function<void()> on_scan;  // runs in the driver's scan callback
  std::unique_ptr<R2000Driver> driver;
  legd::Mutex mu;
  std::vector<LaserScan> scans ABSL_GUARDED_BY(mu);
  std::vector<MonoTime> arrivals ABSL_GUARDED_BY(mu);     // as the driver stamped them
  std::vector<MonoTime> called_at ABSL_GUARDED_BY(mu);    // the clock as each callback began
  std::vector<MonoTime> returned_at ABSL_GUARDED_BY(mu);  // and as it returned
};

struct FaultCase {
  const char* name;
  Transport transport;
  EmulatorFaults faults;
  PacketType packet_type = PacketType::kC;
};

class R2000DriverFaultTest : public ::testing::TestWithParam<FaultCase> {};

TEST_P(R2000DriverFaultTest, StreamsWholeCorrectScans) {
  DriverHarness h(GetParam().faults);
  h.options.transport = GetParam().transport;
  h.options.packet_type = GetParam().packet_type;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(20)) << h.driver->state().last_error;
  h.driver->Stop();
  h.ExpectSceneInEveryScan();
  const auto s = h.driver->state();
  EXPECT_EQ(s.phase, R2000Driver::Phase::kStopped);
  EXPECT_NE(s.device.find("Pepperl+Fuchs"), std::string::npos);
  const EmulatorFaults& f = GetParam().faults;
  if (f.garbage_probability > 0) {
    EXPECT_GT(s.stream.resyncs, 0u);
  }
  if (f.udp_drop_probability > 0) {
    EXPECT_GT(s.stream.lost_packets, 0u);
  }
  EXPECT_EQ(s.stream.mismatched_packets, 0u);
  EXPECT_EQ(s.foreign_datagrams, 0u);
  if (f.garbage_probability == 0 && f.udp_drop_probability == 0) {
    EXPECT_EQ(s.sessions, 1u) << s.last_error;
  }
}

EmulatorFaults Faults(void (*set)(EmulatorFaults*)) {
  EmulatorFaults f;
  set(&f);
  return f;
}

INSTANTIATE_TEST_SUITE_P(
    AllModes, R2000DriverFaultTest,
    ::testing::Values(FaultCase{"tcp", Transport::kTcp, {}}, FaultCase{"udp", Transport::kUdp, {}},
                      FaultCase{"tcp_type_a", Transport::kTcp, {}, PacketType::kA},
                      FaultCase{"udp_type_b", Transport::kUdp, {}, PacketType::kB},
                      FaultCase{"tcp_split", Transport::kTcp,
                                Faults([](EmulatorFaults* f) { f->split_writes = true; })},
                      FaultCase{"tcp_garbage", Transport::kTcp, Faults([](EmulatorFaults* f) {
                                  f->garbage_probability = 0.3;
                                  f->split_writes = true;
                                })},
                      FaultCase{"tcp_v100", Transport::kTcp,
                                Faults([](EmulatorFaults* f) { f->v100_header = true; })},
                      FaultCase{"udp_v100", Transport::kUdp,
                                Faults([](EmulatorFaults* f) { f->v100_header = true; })},
                      FaultCase{"udp_drop", Transport::kUdp,
                                Faults([](EmulatorFaults* f) { f->udp_drop_probability = 0.02; })},
                      FaultCase{"udp_reorder", Transport::kUdp, Faults([](EmulatorFaults* f) {
                                  f->udp_reorder_probability = 0.3;
                                })}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

TEST(R2000DriverTest, UdpReorderLosesNoScan) {
  EmulatorFaults f;
  f.udp_reorder_probability = 0.3;
  DriverHarness h(f);
  h.options.transport = Transport::kUdp;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(30));
  h.driver->Stop();
  EXPECT_EQ(h.driver->state().stream.incomplete_scans, 0u);
  EXPECT_EQ(h.driver->state().stream.lost_packets, 0u);
}

TEST(R2000DriverTest, AStalledStreamIsRestarted) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.Stall();
  ASSERT_TRUE(h.WaitForState([](const R2000Driver::State& s) { return s.sessions >= 2; }));
  EXPECT_NE(h.driver->state().last_error.find("no complete scan"), std::string::npos)
      << h.driver->state().last_error;
  h.emu->SetFaults({});
  const size_t before = h.count();
  ASSERT_TRUE(h.WaitForScans(before + 10));
  EXPECT_EQ(h.driver->state().phase, R2000Driver::Phase::kStreaming);
}

TEST(R2000DriverTest, TheTimerFeedsTheWatchdogAndAnExpiryIsRecovered) {
  DriverHarness h;
  h.options.watchdog_timeout_ms = 300;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  // Fed every 100 ms, so a 300 ms watchdog never fires while streaming.
  absl::SleepFor(absl::Milliseconds(1200));
  EXPECT_EQ(h.emu->stats().watchdog_expiries, 0u);
  EXPECT_EQ(h.driver->state().sessions, 1u);
  EmulatorFaults ignore;
  ignore.ignore_watchdog_feeds = true;
  h.emu->SetFaults(ignore);
  ASSERT_TRUE(h.WaitForState([](const R2000Driver::State& s) { return s.sessions >= 2; }));
  EXPECT_GE(h.emu->stats().watchdog_expiries, 1u);
  h.emu->SetFaults({});
  const size_t before = h.count();
  ASSERT_TRUE(h.WaitForScans(before + 10));
}

TEST(R2000DriverTest, ADeviceRebootMidStreamIsRidden) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.emu->Reboot(absl::Milliseconds(700));
  ASSERT_TRUE(h.WaitForState([](const R2000Driver::State& s) { return s.sessions >= 2; }));
  const size_t before = h.count();
  ASSERT_TRUE(h.WaitForScans(before + 10));
  EXPECT_EQ(h.driver->state().phase, R2000Driver::Phase::kStreaming);
  EXPECT_FALSE(h.driver->state().last_error.empty());
}

TEST(R2000DriverTest, AFullDeviceIsRetriedUntilAHandleFrees) {
  DriverHarness h;
  CurlHttpClient http;
  PfsdpClient other(&http, "127.0.0.1", h.emu->http_port());
  std::vector<std::string> taken;
  for (int i = 0; i < 3; ++i) {
    PfsdpClient::HandleOptions o;
    o.watchdog_timeout_ms = 60000;
    auto handle = other.RequestHandleTcp(o);
    ASSERT_TRUE(handle.ok()) << handle.status();
    taken.push_back(handle->id);
  }
  h.Start();
  ASSERT_TRUE(h.WaitForState([](const R2000Driver::State& s) {
    return s.last_error.find("device error 240") != std::string::npos;
  })) << h.driver->state().last_error;
  EXPECT_EQ(h.count(), 0u);
  ASSERT_TRUE(other.ReleaseHandle(taken[0]).ok());
  ASSERT_TRUE(h.WaitForScans(5));
  for (size_t i = 1; i < taken.size(); ++i) ASSERT_TRUE(other.ReleaseHandle(taken[i]).ok());
}

TEST(R2000DriverTest, AnAbsentDeviceIsReportedAndStopIsPrompt) {
  DriverHarness h;
  h.options.http_port = 1;  // nothing listens there
  h.Start();
  ASSERT_TRUE(h.WaitForState([](const R2000Driver::State& s) {
    return s.phase == R2000Driver::Phase::kReconnecting && s.sessions >= 2;
  }));
  EXPECT_NE(h.driver->state().last_error.find("get_protocol_info"), std::string::npos)
      << h.driver->state().last_error;
  h.driver->Stop();
  EXPECT_EQ(h.driver->state().phase, R2000Driver::Phase::kStopped);
}

struct Reconfiguration {
  const char* parameter;
  const char* value;
  const char* mismatch;
};

class R2000DriverReconfiguredTest : public ::testing::TestWithParam<Reconfiguration> {};

// Another client changes the scan settings mid-stream: the packets say so,
// none of them becomes a scan, the stalled session restarts and sets legd's
// settings again.
TEST_P(R2000DriverReconfiguredTest, PacketsOfOtherSettingsAreNotBelieved) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  ASSERT_EQ(h.emu->HandleCommand("set_parameter", {{GetParam().parameter, GetParam().value}})
                .body["error_code"],
            0);
  ASSERT_TRUE(h.WaitForState([](const R2000Driver::State& s) {
    return s.stream.mismatched_packets > 0 && s.sessions >= 2;
  })) << h.driver->state().last_error;
  const auto s = h.driver->state();
  EXPECT_EQ(s.last_mismatch, GetParam().mismatch);
  EXPECT_NE(s.last_error.find("no complete scan"), std::string::npos) << s.last_error;
  const size_t before = h.count();
  ASSERT_TRUE(h.WaitForScans(before + 10)) << h.driver->state().last_error;
  h.driver->Stop();
  h.ExpectSceneInEveryScan();
}

INSTANTIATE_TEST_SUITE_P(FrequencyAndSamples, R2000DriverReconfiguredTest,
                         ::testing::Values(Reconfiguration{"scan_frequency", "50",
                                                           "scan_frequency 50000 mHz, not 40000"},
                                           Reconfiguration{"samples_per_scan", "3600",
                                                           "num_points_scan 3600, not 5040"}),
                         [](const ::testing::TestParamInfo<Reconfiguration>& i) {
                           return std::string(i.param.parameter);
                         });

// A host at 127.0.0.2 sends well-formed scans of a wall at 1 m to the
// driver's UDP port, numbered as the sensor's next ones and faster than
// it. The socket is connected to the sensor's address, so the kernel
// drops them all: none is counted, none reaches a scan.
TEST(R2000DriverTest, UdpDatagramsFromAnotherAddressNeverReachAScan) {
  DriverHarness h;
  h.options.transport = Transport::kUdp;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(3));
  const auto targets = h.emu->udp_targets();
  ASSERT_EQ(targets.size(), 1u);
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> sent{0};
  std::thread spoofer([&] {
    auto fd = net::BindUdp("127.0.0.2", 0);
    ASSERT_TRUE(fd.ok()) << fd.status();
    ScanOutputSettings so;
    so.samples_per_scan = 5040;
    so.scan_frequency_hz = 40;
    const std::vector<float> ranges(5040, 1.0f), amplitudes(5040, 500.0f);
    while (!stop) {
      uint16_t next = 0;
      {
        legd::MutexLock l(&h.mu);
        next = static_cast<uint16_t>(h.scans.back().sequence + 1);
      }
      for (const ScanPacket& p : MakeScanPackets(so, next, 0, ranges, amplitudes)) {
        const std::string b = EncodeScanPacket(p);
        if (sendto(fd->get(), b.data(), b.size(), 0, reinterpret_cast<const sockaddr*>(&targets[0]),
                   sizeof(targets[0])) > 0) {
          ++sent;
        }
      }
      absl::SleepFor(absl::Milliseconds(5));
    }
  });
  const size_t before = h.count();
  const bool streamed = h.WaitForScans(before + 20);
  stop = true;
  spoofer.join();
  h.driver->Stop();
  ASSERT_TRUE(streamed) << h.driver->state().last_error;
  EXPECT_GT(sent.load(), 500u);
  h.ExpectSceneInEveryScan();
  const auto s = h.driver->state();
  EXPECT_EQ(s.foreign_datagrams, 0u) << "none got past the kernel";
  EXPECT_LE(s.stream.packets, h.emu->stats().packets_sent)
      << "a spoofed datagram counted as a packet";
  EXPECT_EQ(s.stream.lost_packets, 0u);
  EXPECT_EQ(s.sessions, 1u) << s.last_error;
}

// The scan callback is slower than the sensor, so reads back up and one
// read completes several scans: they all carry that read's arrival, not
// the time each was decoded or handed on, and the rate stays finite.
TEST(R2000DriverTest, ScansCompletedByOneReadShareItsArrival) {
  DriverHarness h;
  h.on_scan = [] { absl::SleepFor(absl::Milliseconds(30)); };  // scans come every 25 ms
  h.Start();
  ASSERT_TRUE(h.WaitForScans(30)) << h.driver->state().last_error;
  EXPECT_TRUE(std::isfinite(h.driver->state().scan_rate_hz))
      << "arrivals repeat: no division by zero";
  // The rate is positive once two reads have brought scans (the emulator
  // sends at once, so the first read may bring a backlog of them).
  EXPECT_TRUE(h.WaitForState(
      [](const auto& s) { return s.scan_rate_hz > 0 && std::isfinite(s.scan_rate_hz); }));
  h.driver->Stop();
  legd::MutexLock l(&h.mu);
  int shared = 0;
  for (size_t i = 1; i < h.arrivals.size(); ++i) {
    EXPECT_LE(h.arrivals[i - 1], h.arrivals[i]) << i;
    EXPECT_LE(h.arrivals[i], h.called_at[i]) << i;
    shared += h.arrivals[i] == h.arrivals[i - 1];
  }
  EXPECT_GT(shared, 0) << "no two scans came in one read";
}

// Every tenth scan the callback (the pipeline, on the reader's thread)
// takes 80 ms, three scan periods: the next scan's bytes wait in the socket
// meanwhile. Its arrival is no later than the slow callback's start - it
// came some time after the socket was last seen empty - not the moment
// the reader got back to it, after the callback returned.
TEST(R2000DriverTest, BytesThatWaitedForThePipelineAreDatedNoLaterThanTheyArrived) {
  DriverHarness h;
  h.on_scan = testing::SlowEvery(10, absl::Milliseconds(80));  // scans come every 25 ms
  h.Start();
  ASSERT_TRUE(h.WaitForScans(45)) << h.driver->state().last_error;
  h.driver->Stop();
  legd::MutexLock l(&h.mu);
  testing::ExpectDatedBeforeTheSlowCallsReturned(h.arrivals, h.returned_at, 10);
}

// A scan the sensor sends in one burst arrives over several reads after the
// reader waited idle: it is dated from the burst, not from before the wait
// (it was dated a whole period early, so its setpoint went stale before the
// next scan came). The callback is quick, so nothing waits for it.
class BurstArrival : public ::testing::TestWithParam<Transport> {};

TEST_P(BurstArrival, AScanIsDatedFromItsBurstNotFromBeforeTheIdleWait) {
  DriverHarness h;
  h.options.transport = GetParam();
  h.Start();
  ASSERT_TRUE(h.WaitForScans(40)) << h.driver->state().last_error;
  h.driver->Stop();
  legd::MutexLock l(&h.mu);
  std::vector<double> lead_ms;  // how long before its callback a scan is dated
  for (size_t i = 5; i < h.arrivals.size(); ++i) {
    EXPECT_LE(h.arrivals[i], h.called_at[i]) << i;
    lead_ms.push_back(absl::ToDoubleMilliseconds(h.called_at[i] - h.arrivals[i]));
  }
  std::nth_element(lead_ms.begin(), lead_ms.begin() + lead_ms.size() / 2, lead_ms.end());
  // Scans come every 25 ms; dated before the wait, the median was about that.
  EXPECT_LT(lead_ms[lead_ms.size() / 2], 10.0) << "median ms from arrival to the callback";
}

INSTANTIATE_TEST_SUITE_P(Transports, BurstArrival,
                         ::testing::Values(Transport::kTcp, Transport::kUdp),
                         [](const ::testing::TestParamInfo<Transport>& p) {
                           return p.param == Transport::kTcp ? "tcp" : "udp";
                         });

// The driver's timeouts run on the clock it was given, and on its
// monotonic reading. A fake clock that never moves never times out, so a
// test that needs a timeout moves it.
TEST(R2000DriverTest, TheDataTimeoutRunsOnTheInjectedMonotonicClock) {
  legd::testing::FakeClock fake;
  DriverHarness h;
  h.clock = &fake;
  // The watchdog feeder runs on the same fake clock, so it does not feed
  // while the clock stands still: a watchdog that outlasts the test.
  h.options.watchdog_timeout_ms = 3600000;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  h.Stall();
  absl::SleepFor(h.options.data_timeout * 2);
  fake.StepWall(absl::Hours(1));  // the wall clock alone is no time passing
  absl::SleepFor(absl::Milliseconds(300));
  EXPECT_EQ(h.driver->state().sessions, 1u) << h.driver->state().last_error;
  fake.Advance(absl::Milliseconds(500));
  ASSERT_TRUE(h.WaitForState([](const R2000Driver::State& s) { return s.sessions >= 2; }));
  EXPECT_NE(h.driver->state().last_error.find("no complete scan for 500ms"), std::string::npos)
      << h.driver->state().last_error;
  legd::MutexLock l(&h.mu);
  for (const MonoTime& a : h.arrivals)
    EXPECT_EQ(a, MonoTime::FromEpoch(absl::Hours(1000))) << "the fake's reading";
}

// Steps of the wall clock (NTP, `date -s`) while streaming: the session
// goes on, and arrivals keep to the monotonic clock.
TEST(R2000DriverTest, AWallClockStepDoesNotInterruptTheStream) {
  legd::testing::FakeClock fake;
  std::atomic<bool> stop{false};
  std::thread ticker([&] {
    while (!stop) {
      absl::SleepFor(absl::Milliseconds(5));
      fake.Advance(absl::Milliseconds(5));
    }
  });
  DriverHarness h;
  h.clock = &fake;
  h.Start();
  bool streamed = h.WaitForScans(5);
  for (absl::Duration step : {absl::Hours(1), -absl::Hours(2)}) {
    fake.StepWall(step);
    streamed = streamed && h.WaitForScans(h.count() + 10);
  }
  stop = true;
  ticker.join();
  h.driver->Stop();
  ASSERT_TRUE(streamed) << h.driver->state().last_error;
  EXPECT_EQ(h.driver->state().sessions, 1u) << h.driver->state().last_error;
  legd::MutexLock l(&h.mu);
  for (size_t i = 1; i < h.arrivals.size(); ++i) {
    EXPECT_LE(h.arrivals[i - 1], h.arrivals[i]);
    EXPECT_LT(h.arrivals[i] - h.arrivals[i - 1], absl::Seconds(1))
        << "a step showed in the arrivals";
  }
}

// The sensor's clock set far ahead or behind mid-stream: scans keep coming,
// and their stamps stay on the host's time (tracking sees no jump).
TEST(R2000DriverTest, ASensorClockSteppedEitherWayKeepsTheStreamAndItsStamps) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5)) << h.driver->state().last_error;
  for (double offset : {1000.0, -3600.0, 0.0}) {
    EmulatorFaults f;
    f.timestamp_offset_s = offset;
    h.emu->SetFaults(f);
    const size_t before = h.count();
    ASSERT_TRUE(h.WaitForScans(before + 10))
        << "offset " << offset << ": " << h.driver->state().last_error;
    const absl::Time now = absl::Now();
    legd::MutexLock l(&h.mu);
    // From the first scan after the one before the step: one whose packets
    // straddle the step too. The mapping re-learns from the first packets
    // after a step, whose delivery delay it cannot yet tell from the
    // offset, so the scan after the step may be dated up to a delivery late
    // (on a loaded host, most of a period: the next scan then lands a
    // millisecond or two before it). The tracker takes such a scan at the
    // last one's time; what must never happen is a jump by the step.
    const absl::Duration period = absl::Seconds(1.0 / h.options.scan_frequency_hz);
    for (size_t i = before; i < h.scans.size(); ++i) {
      const absl::Duration step = h.scans[i].acquisition_time - h.scans[i - 1].acquisition_time;
      EXPECT_GT(step, -period) << "offset " << offset << ", scan " << i;
      EXPECT_LT(step, absl::Seconds(1)) << "offset " << offset << ", scan " << i;
    }
    // On the host's time: the newest scan was measured just now.
    EXPECT_LT(absl::AbsDuration(now - h.scans.back().acquisition_time), absl::Seconds(1))
        << "offset " << offset;
  }
  EXPECT_EQ(h.driver->state().sessions, 1u) << h.driver->state().last_error;
}

TEST(PfsdpClientTest, DeviceErrorsComeBackAsStatus) {
  DriverHarness h;
  CurlHttpClient http;
  PfsdpClient c(&http, "127.0.0.1", h.emu->http_port());
  auto info = c.GetProtocolInfo();
  ASSERT_TRUE(info.ok()) << info.status();
  EXPECT_EQ(info->protocol_name, "pfsdp");
  EXPECT_EQ(info->version_major, 1);
  auto params = c.GetParameters({"samples_per_scan", "vendor"});
  ASSERT_TRUE(params.ok()) << params.status();
  EXPECT_EQ((*params)["samples_per_scan"], "3600");
  auto s = c.SetParameters({{"samples_per_scan", "1234"}});
  EXPECT_EQ(s.code(), absl::StatusCode::kOutOfRange) << s;
  EXPECT_NE(s.message().find("device error 210"), std::string::npos) << s;
  s = c.SetParameters({{"radial_range_max", "5"}});
  EXPECT_EQ(s.code(), absl::StatusCode::kPermissionDenied) << s;
  EXPECT_EQ(c.FeedWatchdog("s42").code(), absl::StatusCode::kFailedPrecondition);
  EXPECT_EQ(c.Command("self_destruct").status().code(), absl::StatusCode::kUnimplemented);
  // Values with reserved characters travel percent-encoded.
  ASSERT_TRUE(c.SetParameters({{"user_tag", "hall 3; dock & bay"}}).ok());
  EXPECT_EQ((*c.GetParameters({"user_tag"}))["user_tag"], "hall 3; dock & bay");
}

}  // namespace
}  // namespace legd::r2000
