// The live driver against the emulator over loopback: TCP and UDP, every
// fault mode, watchdog expiry, a reboot mid-stream, a full device, device
// errors - and no handle left open afterwards.

#include "drivers/r2000/r2000_driver.h"

#include <cmath>

#include "absl/strings/match.h"
#include "server/common/mutex.h"
#include "drivers/r2000/emulator/r2000_emulator.h"
#include "drivers/r2000/pfsdp_client.h"
#include "gtest/gtest.h"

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
        options, std::make_unique<CurlHttpClient>(),
        [this](perception::LaserScan s, double /*decode_s*/) {
          legd::MutexLock l(&mu);
          scans.push_back(std::move(s));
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
    for (absl::Time end = absl::Now() + kWait; absl::Now() < end; absl::SleepFor(absl::Milliseconds(10))) {
      if (pred(driver->state())) return true;
    }
    return false;
  }
  size_t count() {
    legd::MutexLock l(&mu);
    return scans.size();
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
  std::unique_ptr<R2000Driver> driver;
  legd::Mutex mu;
  std::vector<perception::LaserScan> scans ABSL_GUARDED_BY(mu);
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
    EXPECT_GT(s.resyncs, 0u);
  }
  if (f.udp_drop_probability > 0) {
    EXPECT_GT(s.lost_packets, 0u);
  }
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
    ::testing::Values(
        FaultCase{"tcp", Transport::kTcp, {}}, FaultCase{"udp", Transport::kUdp, {}},
        FaultCase{"tcp_type_a", Transport::kTcp, {}, PacketType::kA},
        FaultCase{"udp_type_b", Transport::kUdp, {}, PacketType::kB},
        FaultCase{"tcp_split", Transport::kTcp, Faults([](EmulatorFaults* f) { f->split_writes = true; })},
        FaultCase{"tcp_garbage", Transport::kTcp,
                  Faults([](EmulatorFaults* f) { f->garbage_probability = 0.3; f->split_writes = true; })},
        FaultCase{"tcp_v100", Transport::kTcp, Faults([](EmulatorFaults* f) { f->v100_header = true; })},
        FaultCase{"udp_v100", Transport::kUdp, Faults([](EmulatorFaults* f) { f->v100_header = true; })},
        FaultCase{"udp_drop", Transport::kUdp, Faults([](EmulatorFaults* f) { f->udp_drop_probability = 0.02; })},
        FaultCase{"udp_reorder", Transport::kUdp,
                  Faults([](EmulatorFaults* f) { f->udp_reorder_probability = 0.3; })}),
    [](const ::testing::TestParamInfo<FaultCase>& i) { return std::string(i.param.name); });

TEST(R2000DriverTest, UdpReorderLosesNoScan) {
  EmulatorFaults f;
  f.udp_reorder_probability = 0.3;
  DriverHarness h(f);
  h.options.transport = Transport::kUdp;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(30));
  h.driver->Stop();
  EXPECT_EQ(h.driver->state().incomplete_scans, 0u);
  EXPECT_EQ(h.driver->state().lost_packets, 0u);
}

TEST(R2000DriverTest, AStalledStreamIsRestarted) {
  DriverHarness h;
  h.Start();
  ASSERT_TRUE(h.WaitForScans(5));
  EmulatorFaults stall;
  stall.stall = true;
  h.emu->SetFaults(stall);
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
