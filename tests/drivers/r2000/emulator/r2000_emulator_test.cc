// The emulator's HTTP command interface as real clients meet it: raw
// HTTP/1.0 without a Host header, percent-encoding, a trailing ';', one
// reply per connection, the handle limit and the watchdog.

#include "drivers/r2000/emulator/r2000_emulator.h"

#include <sys/socket.h>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "drivers/net/socket.h"
#include "drivers/r2000/pfsdp_reply.h"
#include "drivers/r2000/stream_framer.h"
#include "gtest/gtest.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/thread_wait.h"

namespace legd::r2000 {
namespace {

// Sends `request` verbatim and reads until the server closes (which it must).
std::string RawHttp(uint16_t port, const std::string& request) {
  auto fd = net::ConnectTcp("127.0.0.1", port, absl::Seconds(2));
  EXPECT_TRUE(fd.ok()) << fd.status();
  if (!fd.ok()) return "";
  send(fd->get(), request.data(), request.size(), MSG_NOSIGNAL);
  std::string reply;
  char buf[4096];
  for (;;) {
    auto readable = net::WaitReadable(fd->get(), absl::Seconds(3));
    if (!readable.ok() || !*readable) {
      ADD_FAILURE() << "server did not close the connection after its reply";
      break;
    }
    const ssize_t n = recv(fd->get(), buf, sizeof(buf), 0);
    if (n <= 0) break;
    reply.append(buf, static_cast<size_t>(n));
  }
  return reply;
}

nlohmann::json Body(const std::string& reply) {
  const size_t at = reply.find("\r\n\r\n");
  EXPECT_NE(at, std::string::npos) << reply;
  return nlohmann::json::parse(reply.substr(at + 4), nullptr, false);
}

class R2000EmulatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto e = R2000Emulator::Start({});
    ASSERT_TRUE(e.ok()) << e.status();
    emu_ = std::move(*e);
  }
  std::unique_ptr<R2000Emulator> emu_;
};

TEST_F(R2000EmulatorTest, Http10WithoutHostPercentEncodingAndATrailingSeparator) {
  const std::string reply = RawHttp(
      emu_->http_port(),
      "GET /cmd/get_parameter?list=scan_frequency%3Bsamples_per_scan;vendor; HTTP/1.0\r\n\r\n");
  EXPECT_TRUE(absl::StartsWith(reply, "HTTP/1.0 200")) << reply;
  const auto body = Body(reply);
  EXPECT_EQ(body["error_code"], 0);
  EXPECT_EQ(body["scan_frequency"], 35);
  EXPECT_EQ(body["samples_per_scan"], 3600);
  EXPECT_EQ(body["vendor"], "Pepperl+Fuchs");
}

TEST_F(R2000EmulatorTest, HttpStatusCodes) {
  EXPECT_TRUE(absl::StartsWith(RawHttp(emu_->http_port(), "GET /cmd/warp HTTP/1.0\r\n\r\n"),
                               "HTTP/1.0 404"));
  EXPECT_TRUE(absl::StartsWith(RawHttp(emu_->http_port(), "GET /index.html HTTP/1.0\r\n\r\n"),
                               "HTTP/1.0 404"));
  EXPECT_TRUE(absl::StartsWith(
      RawHttp(emu_->http_port(),
              "POST /cmd/get_protocol_info HTTP/1.1\r\nHost: x\r\nContent-Length: 0\r\n\r\n"),
      "HTTP/1.0 405"));
}

TEST_F(R2000EmulatorTest, DeviceErrorCodes) {
  EXPECT_EQ(emu_->HandleCommand("set_parameter", {{"angular_fov", "1"}}).body["error_code"],
            kPfsdpReadOnly);
  EXPECT_EQ(emu_->HandleCommand("get_parameter", {{"list", "nope"}}).body["error_code"],
            kPfsdpUnknownParameter);
  EXPECT_EQ(emu_->HandleCommand("get_parameter", {}).body["error_code"], kPfsdpArgumentMissing);
  EXPECT_EQ(emu_->HandleCommand("get_protocol_info", {{"x", "1"}}).body["error_code"],
            kPfsdpUnknownArgument);
  EXPECT_EQ(emu_->HandleCommand("feed_watchdog", {{"handle", "s99"}}).body["error_code"],
            kPfsdpInvalidHandle);
  EXPECT_EQ(
      emu_->HandleCommand("request_handle_udp", {{"address", "127.0.0.1"}}).body["error_code"],
      kPfsdpArgumentMissing);
  EXPECT_EQ(emu_->HandleCommand("request_handle_tcp", {{"packet_type", "Z"}}).body["error_code"],
            kPfsdpInvalidValue);
  EXPECT_EQ(
      emu_->HandleCommand("request_handle_tcp", {{"watchdogtimeout", "5"}}).body["error_code"],
      kPfsdpOutOfRange);
  EXPECT_EQ(emu_->open_handles(), 0);  // refused requests leave nothing behind
}

TEST_F(R2000EmulatorTest, AtMostThreeHandlesAndReleaseFreesOne) {
  std::vector<std::string> ids;
  for (int i = 0; i < 3; ++i) {
    const auto r = emu_->HandleCommand("request_handle_tcp", {{"packet_type", "C"}});
    ASSERT_EQ(r.body["error_code"], 0) << r.body;
    EXPECT_GT(r.body["port"].get<int>(), 0);
    ids.push_back(r.body["handle"]);
  }
  EXPECT_EQ(emu_->HandleCommand("request_handle_tcp", {}).body["error_code"], kPfsdpInUse);
  EXPECT_EQ(emu_->HandleCommand("release_handle", {{"handle", ids[1]}}).body["error_code"], 0);
  EXPECT_EQ(emu_->open_handles(), 2);
  EXPECT_EQ(emu_->HandleCommand("request_handle_tcp", {}).body["error_code"], 0);
  const auto config = emu_->HandleCommand("get_scanoutput_config", {{"handle", ids[0]}}).body;
  EXPECT_EQ(config["packet_type"], "C");
  EXPECT_EQ(config["watchdog"], "on");
  EXPECT_EQ(config["watchdogtimeout"], 60000);
}

// The watchdog runs on the device's clock, here a fake one: the handle
// lives exactly as long as its timeout after the last feed, however late
// the emulator's scan loop looks.
TEST(R2000EmulatorWatchdogTest, AnUnfedWatchdogDropsTheHandleAfterItsTimeout) {
  legd::testing::FakeClock clock;
  R2000Emulator::Options options;
  options.clock = &clock;
  auto e = R2000Emulator::Start(options);
  ASSERT_TRUE(e.ok()) << e.status();
  R2000Emulator& emu = **e;
  // Two turns of the scan loop (which checks the watchdogs) after now.
  const auto two_turns = [&] {
    const uint64_t from = emu.stats().scans;
    ASSERT_TRUE(
        legd::testing::Eventually([&] { return emu.stats().scans >= from + 2; }, absl::Seconds(1)))
        << "the scan loop stopped";
  };
  const auto r = emu.HandleCommand("request_handle_tcp", {{"watchdogtimeout", "200"}});
  ASSERT_EQ(r.body["error_code"], 0);
  const std::string id = r.body["handle"];
  clock.Advance(absl::Milliseconds(200));
  two_turns();
  EXPECT_EQ(emu.open_handles(), 1) << "at its timeout, not past it";
  ASSERT_EQ(emu.HandleCommand("feed_watchdog", {{"handle", id}}).body["error_code"], 0);
  clock.Advance(absl::Milliseconds(200));
  two_turns();
  EXPECT_EQ(emu.open_handles(), 1) << "fed: 200 ms since the feed, 400 ms since the request";
  clock.Advance(absl::Milliseconds(1));
  two_turns();
  EXPECT_EQ(emu.open_handles(), 0);
  EXPECT_EQ(emu.stats().watchdog_expiries, 1u);
  EXPECT_EQ(emu.HandleCommand("feed_watchdog", {{"handle", id}}).body["error_code"],
            kPfsdpInvalidHandle);
}

// A reboot lasts its time on the device's clock: no answer until then.
TEST(R2000EmulatorWatchdogTest, ARebootLastsItsTimeOnTheDevicesClock) {
  legd::testing::FakeClock clock;
  R2000Emulator::Options options;
  options.clock = &clock;
  options.reboot_time = absl::Seconds(2);
  auto e = R2000Emulator::Start(options);
  ASSERT_TRUE(e.ok()) << e.status();
  R2000Emulator& emu = **e;
  const std::string get = "GET /cmd/get_protocol_info HTTP/1.0\r\n\r\n";
  ASSERT_NE(RawHttp(emu.http_port(), get).find("200 OK"), std::string::npos);
  emu.Reboot(absl::Seconds(2));
  clock.Advance(absl::Milliseconds(1999));
  EXPECT_EQ(RawHttp(emu.http_port(), get), "") << "still rebooting: closed unanswered";
  clock.Advance(absl::Milliseconds(1));
  EXPECT_NE(RawHttp(emu.http_port(), get).find("200 OK"), std::string::npos);
}

TEST_F(R2000EmulatorTest, TcpOutputFlagsNewSettingsAfterAFrequencyChange) {
  const auto r = emu_->HandleCommand("request_handle_tcp", {{"packet_type", "C"}});
  ASSERT_EQ(r.body["error_code"], 0);
  const std::string id = r.body["handle"];
  auto fd = net::ConnectTcp("127.0.0.1", r.body["port"].get<uint16_t>(), absl::Seconds(2));
  ASSERT_TRUE(fd.ok()) << fd.status();
  ASSERT_EQ(emu_->HandleCommand("start_scanoutput", {{"handle", id}}).body["error_code"], 0);
  ASSERT_EQ(emu_->HandleCommand("set_parameter", {{"scan_frequency", "50"}}).body["error_code"], 0);
  StreamFramer framer;
  std::vector<uint8_t> buf(65536), packet;
  bool flagged = false, at_50_hz = false;
  for (int i = 0; i < 200 && !(flagged && at_50_hz); ++i) {
    if (!*net::WaitReadable(fd->get(), absl::Seconds(1))) break;
    const ssize_t n = recv(fd->get(), buf.data(), buf.size(), 0);
    ASSERT_GT(n, 0);
    framer.Append(absl::MakeConstSpan(buf.data(), static_cast<size_t>(n)));
    while (framer.Next(&packet)) {
      auto p = ParseScanPacket(packet);
      ASSERT_TRUE(p.ok()) << p.status();
      EXPECT_EQ(p->header.header_size, 76);
      EXPECT_EQ(p->header.num_points_scan, 3600);
      if (p->header.scan_frequency_mhz == 50000) {
        at_50_hz = true;
        flagged |=
            (p->header.status_flags & kNewSettings) && (p->header.status_flags & kUnstableRotation);
      }
    }
  }
  EXPECT_TRUE(at_50_hz);
  EXPECT_TRUE(flagged) << "new_settings and unstable_rotation after the change";
  EXPECT_EQ(emu_->HandleCommand("release_handle", {{"handle", id}}).body["error_code"], 0);
}

}  // namespace
}  // namespace legd::r2000
