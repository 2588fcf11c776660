// The emulated SICK device over loopback with a plain client of its own
// (no driver): the session's answers in both dialects, scans that decode
// to the scene, the encoder's telegrams through the decoder, and faults.

#include "drivers/sick/emulator/sick_emulator.h"

#include <sys/socket.h>

#include <cmath>
#include <optional>

#include "absl/time/clock.h"
#include "drivers/net/socket.h"
#include "drivers/sick/cola_telegram.h"
#include "drivers/sick/cola_writer.h"
#include "drivers/sick/sopas_commands.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"

namespace legd::sick {
namespace {

constexpr absl::Duration kWait = absl::Seconds(5);

// A client that sends one request and reads telegrams until a deadline.
class RawClient {
 public:
  RawClient(Dialect dialect, uint16_t port) : dialect_(dialect), framer_(dialect) {
    auto fd = net::ConnectTcp("127.0.0.1", port, absl::Seconds(2));
    EXPECT_TRUE(fd.ok()) << fd.status();
    if (fd.ok()) fd_ = std::move(*fd);
  }
  void Send(const std::string& payload) {
    const std::string f = FrameTelegram(dialect_, payload);
    ASSERT_EQ(send(fd_.get(), f.data(), f.size(), MSG_NOSIGNAL), static_cast<ssize_t>(f.size()));
  }
  // The next telegram whose type is `type` (others skipped), or nullopt.
  std::optional<Telegram> Read(const std::string& type, std::string* payload = nullptr) {
    for (const absl::Time end = absl::Now() + kWait; absl::Now() < end;) {
      std::string p;
      while (framer_.Next(&p)) {
        auto t = ParseTelegram(dialect_, p);
        if (t.ok() && (t->type == type || (type != "sFA" && t->is_error()))) {
          if (payload != nullptr) *payload = p;
          return *t;
        }
      }
      auto readable = net::WaitReadable(fd_.get(), absl::Milliseconds(50));
      if (!readable.ok() || !*readable) continue;
      uint8_t buf[8192];
      const ssize_t n = recv(fd_.get(), buf, sizeof(buf), 0);
      if (n <= 0) {
        closed_ = true;
        return std::nullopt;
      }
      framer_.Append(absl::MakeConstSpan(buf, static_cast<size_t>(n)));
    }
    return std::nullopt;
  }
  std::optional<Telegram> Ask(const std::string& payload) {
    Send(payload);
    auto t = ParseTelegram(dialect_, payload);
    return Read(t.ok() ? AnswerType(t->type) : "sFA");
  }
  ColaFramer& framer() { return framer_; }
  bool closed() const { return closed_; }

 private:
  Dialect dialect_;
  net::UniqueFd fd_;
  ColaFramer framer_;
  bool closed_ = false;
};

std::unique_ptr<SickEmulator> StartEmulator(Dialect dialect, SickModel model = Tim571Model(),
                                            SickEmulatorFaults faults = {}) {
  SickEmulator::Options o;
  o.dialect = dialect;
  o.model = std::move(model);
  o.faults = faults;
  auto e = SickEmulator::Start(o);
  EXPECT_TRUE(e.ok()) << e.status();
  return e.ok() ? std::move(*e) : nullptr;
}

class SickEmulatorDialectTest : public ::testing::TestWithParam<Dialect> {};

TEST_P(SickEmulatorDialectTest, AnswersTheSessionCommands) {
  const Dialect d = GetParam();
  auto emu = StartEmulator(d);
  ASSERT_NE(emu, nullptr);
  RawClient c(d, emu->port());
  auto login = c.Ask(SetAccessModeRequest(d, 3, kPasswordAuthorizedClient));
  ASSERT_TRUE(login);
  EXPECT_EQ(*DecodeByteResult(d, *login), 1);
  EXPECT_EQ(*DecodeByteResult(d, *c.Ask(SetAccessModeRequest(d, 3, 0x12345678))), 0)
      << "a wrong password";
  auto ident = c.Ask(ReadRequest(d, "DeviceIdent"));
  ASSERT_TRUE(ident);
  EXPECT_EQ(DecodeDeviceIdent(d, *ident)->type, "TiM571");
  EXPECT_EQ(*DecodeByteResult(d, *c.Ask(ReadRequest(d, "SCdevicestate"))), kDeviceStateReady);
  EXPECT_EQ(*DecodeByteResult(d, *c.Ask(MethodRequest(d, "LMCstartmeas"))), 0);
  EXPECT_EQ(*DecodeByteResult(d, *c.Ask(MethodRequest(d, "Run"))), 1);
  auto unknown = c.Ask(ReadRequest(d, "NoSuchVariable"));
  ASSERT_TRUE(unknown);
  EXPECT_TRUE(unknown->is_error());
  EXPECT_EQ(unknown->error_code, 3);
  auto write = c.Ask(ColaWriter(d, "sWN", "LMDscandatacfg").U8(1).U8(0).payload());
  ASSERT_TRUE(write);
  EXPECT_TRUE(CheckAnswer(*write, "sWN", "LMDscandatacfg").ok());
  EXPECT_EQ(*DecodeByteResult(d, *c.Ask(EventRequest(d, "LMDscandata", true))), 1);
}

TEST_P(SickEmulatorDialectTest, StreamsScansOfTheScene) {
  const Dialect d = GetParam();
  auto emu = StartEmulator(d);
  ASSERT_NE(emu, nullptr);
  RawClient c(d, emu->port());
  ASSERT_TRUE(c.Ask(EventRequest(d, "LMDscandata", true)));
  int previous = -1;
  for (int i = 0; i < 5; ++i) {
    std::string payload;
    ASSERT_TRUE(c.Read("sSN", &payload)) << i;
    auto scan = DecodeLmdScanData(d, payload);
    ASSERT_TRUE(scan.ok()) << scan.status();
    EXPECT_EQ(scan->scan_frequency, 1500u);
    ASSERT_EQ(scan->channels16.size(), 1u);
    ASSERT_EQ(scan->channels8.size(), 1u) << "a TiM sends RSSI in the 8-bit block";
    EXPECT_EQ(scan->channels16[0].data.size(), 811u);
    auto s = ToLaserScan(*scan, {});
    ASSERT_TRUE(s.ok());
    // Point 405 is at SICK 89.9865°, straight ahead: the static room's wall
    // at 7 m.
    EXPECT_NEAR(s->ranges_m[405], 7.0, 0.002);
    EXPECT_NEAR(s->BeamAngle(405), 0.0, 0.001);
    if (previous >= 0) {
      EXPECT_EQ(scan->telegram_counter, static_cast<uint16_t>(previous + 1));
    }
    previous = scan->telegram_counter;
  }
  // The poll gives the same body as sRA.
  std::string polled;
  c.Send(ReadRequest(d, "LMDscandata"));
  ASSERT_TRUE(c.Read("sRA", &polled));
  auto p = DecodeLmdScanData(d, polled);
  ASSERT_TRUE(p.ok()) << p.status();
  EXPECT_TRUE(p->polled);
}

TEST_P(SickEmulatorDialectTest, RenderedScansRoundTripThroughTheDecoder) {
  const Dialect d = GetParam();
  for (const SickModel& m : {Tim571Model(), Lms111Model(), Lms511Model()}) {
    auto emu = StartEmulator(d, m);
    ASSERT_NE(emu, nullptr);
    LmdScanData scan = emu->RenderScan(7, 0xFFFFFF00u);
    scan.name = "my device";  // a name with a space in it, as TiMs send
    for (bool decimal : {false, true}) {
      auto back = DecodeLmdScanData(d, EncodeLmdScanData(d, scan, decimal));
      ASSERT_TRUE(back.ok()) << m.name << ": " << back.status();
      EXPECT_EQ(EncodeLmdScanData(Dialect::kColaB, *back), EncodeLmdScanData(Dialect::kColaB, scan))
          << m.name;
      EXPECT_EQ(*back->name, "my device");
    }
    const LmdChannel* rssi = FindChannel(scan, "RSSI1");
    ASSERT_NE(rssi, nullptr);
    EXPECT_EQ(m.rssi_16bit, !scan.channels16.empty() && scan.channels16.back().content == "RSSI1")
        << m.name;
    EXPECT_EQ(scan.channels16[0].data.size(), m.points);
  }
}

INSTANTIATE_TEST_SUITE_P(BothDialects, SickEmulatorDialectTest,
                         ::testing::Values(Dialect::kColaA, Dialect::kColaB),
                         [](const ::testing::TestParamInfo<Dialect>& i) {
                           return std::string(i.param == Dialect::kColaA ? "ColaA" : "ColaB");
                         });

TEST(SickEmulatorTest, TheWrongDialectIsSilence) {
  auto emu = StartEmulator(Dialect::kColaB);
  ASSERT_NE(emu, nullptr);
  RawClient c(Dialect::kColaA, emu->port());
  c.Send(ReadRequest(Dialect::kColaA, "DeviceIdent"));
  absl::SleepFor(absl::Milliseconds(300));
  EXPECT_EQ(emu->stats().requests, 0u) << "a CoLa-B device frames no CoLa-A request";
}

TEST(SickEmulatorTest, FaultsShowInTheStream) {
  SickEmulatorFaults f;
  f.bad_checksum_probability = 0.5;
  f.garbage_probability = 0.5;
  f.split_writes = true;
  auto emu = StartEmulator(Dialect::kColaB, Lms111Model(), f);  // 50 Hz
  ASSERT_NE(emu, nullptr);
  RawClient c(Dialect::kColaB, emu->port());
  ASSERT_TRUE(c.Ask(EventRequest(Dialect::kColaB, "LMDscandata", true)));
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(c.Read("sSN")) << i;
  EXPECT_GT(c.framer().bad_checksums(), 0u);
  EXPECT_GT(c.framer().resyncs(), 0u);
  EXPECT_GT(emu->stats().garbage_bytes, 0u);
}

TEST(SickEmulatorTest, DeviceErrorAndReboot) {
  auto emu = StartEmulator(Dialect::kColaA, Lms111Model());
  ASSERT_NE(emu, nullptr);
  SickEmulatorFaults f;
  f.device_error = true;
  emu->SetFaults(f);
  {
    RawClient c(Dialect::kColaA, emu->port());
    EXPECT_EQ(
        *DecodeByteResult(Dialect::kColaA, *c.Ask(ReadRequest(Dialect::kColaA, "SCdevicestate"))),
        kDeviceStateError);
    ASSERT_TRUE(c.Ask(EventRequest(Dialect::kColaA, "LMDscandata", true)));
    std::string payload;
    ASSERT_TRUE(c.Read("sSN", &payload));
    EXPECT_EQ(ClassifyDeviceStatus(*DecodeLmdScanData(Dialect::kColaA, payload)),
              DeviceStatus::kError);
    emu->Reboot(absl::Milliseconds(200));
    // What was sent before the reboot is still read; then the end.
    for (int i = 0; i < 100 && c.Read("sSN"); ++i) {
    }
    EXPECT_TRUE(c.closed()) << "a reboot closes the connection";
  }
  emu->SetFaults({});
  // Up again: a new connection streams, counting from 0.
  for (const absl::Time end = absl::Now() + kWait; absl::Now() < end;) {
    RawClient c(Dialect::kColaA, emu->port());
    if (!c.Ask(EventRequest(Dialect::kColaA, "LMDscandata", true))) {
      absl::SleepFor(absl::Milliseconds(50));
      continue;
    }
    std::string payload;
    ASSERT_TRUE(c.Read("sSN", &payload));
    auto scan = DecodeLmdScanData(Dialect::kColaA, payload);
    ASSERT_TRUE(scan.ok());
    EXPECT_EQ(ClassifyDeviceStatus(*scan), DeviceStatus::kOk);
    EXPECT_LT(scan->time_since_startup_us, 5'000'000u) << "the device clock restarted";
    return;
  }
  FAIL() << "the emulator did not come back";
}

// The device's clock is the emulator's clock (here a fake one): a scan's
// time since start-up is that clock's, and a reboot lasts its time on it
// and restarts the count.
TEST(SickEmulatorClockTest, TheDeviceClockAndRebootsRunOnTheEmulatorsClock) {
  legd::testing::FakeClock clock;
  SickEmulator::Options o;
  o.dialect = Dialect::kColaB;
  o.clock = &clock;
  auto e = SickEmulator::Start(o);
  ASSERT_TRUE(e.ok()) << e.status();
  SickEmulator& emu = **e;
  const auto first_scan_us = [&]() -> std::optional<uint32_t> {
    RawClient c(Dialect::kColaB, emu.port());
    if (!c.Ask(EventRequest(Dialect::kColaB, "LMDscandata", true))) return std::nullopt;
    std::string payload;
    if (!c.Read("sSN", &payload)) return std::nullopt;
    auto scan = DecodeLmdScanData(Dialect::kColaB, payload);
    if (!scan.ok()) return std::nullopt;
    return scan->time_since_startup_us;
  };
  // A scan is stamped at its first point: a scan's duration (the TiM571's
  // 811 points measured at 16.2 kHz: 50 ms) before it is sent.
  const SickModel model = Tim571Model();
  const uint32_t scan_us = static_cast<uint32_t>(model.points * 1e4 / model.measurement_frequency);
  clock.Advance(absl::Seconds(10));
  const auto up = first_scan_us();
  ASSERT_TRUE(up.has_value());
  EXPECT_EQ(*up, 10'000'000u - scan_us) << "10 s of the emulator's clock since power-on";
  emu.Reboot(absl::Seconds(2));
  clock.Advance(absl::Milliseconds(1999));
  {
    RawClient c(Dialect::kColaB, emu.port());
    EXPECT_FALSE(c.Ask(ReadRequest(Dialect::kColaB, "SCdevicestate")).has_value());
    EXPECT_TRUE(c.closed()) << "still rebooting: closed at once";
  }
  clock.Advance(absl::Milliseconds(1) + absl::Seconds(3));
  const auto after = first_scan_us();
  ASSERT_TRUE(after.has_value());
  EXPECT_EQ(*after, 3'000'000u - scan_us) << "counted from when it came up again";
}

TEST(SickEmulatorTest, ParsesFaults) {
  auto f = ParseSickEmulatorFaults(
      "stall,garbage=0.1,bad_checksum=1,drop=0,device_error,timestamp_offset_us=-5");
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_TRUE(f->stall);
  EXPECT_EQ(f->garbage_probability, 0.1);
  EXPECT_EQ(f->bad_checksum_probability, 1.0);
  EXPECT_TRUE(f->device_error);
  EXPECT_EQ(f->timestamp_offset_us, -5);
  EXPECT_TRUE(ParseSickEmulatorFaults("").ok());
  EXPECT_FALSE(ParseSickEmulatorFaults("garbage=2").ok());
  EXPECT_FALSE(ParseSickEmulatorFaults("garbage=nan").ok());
  EXPECT_FALSE(ParseSickEmulatorFaults("sparks").ok());
}

}  // namespace
}  // namespace legd::sick
