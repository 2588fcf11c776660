// The Foxglove WebSocket live connection end to end: the real daemon on the
// simulation, read by Foxglove's own client library (@foxglove/ws-protocol
// in Node, tests/js/foxglove_client.mjs) decoding with protobufjs from the
// advertised schemas; who may connect; a client that stops reading.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/time/clock.h"
#include "client/legd_client.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "tests/testing/daemon_process.h"
#include "tests/testing/subprocess.h"

namespace legd {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr char kToken[] = "0123456789abcdef-foxglove";

class FoxgloveIntegrationTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir(); }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<testing::DaemonProcess> Start(const std::string& config,
                                                std::vector<std::string> args = {}) {
    std::ofstream(dir_ + "/legd.conf") << config;
    args.push_back("--config=" + dir_ + "/legd.conf");
    args.push_back("--lidar=sim://messy_indoor");
    auto d = testing::DaemonProcess::Start(dir_, args);
    EXPECT_TRUE(d.ok()) << d.status();
    return d.ok() ? std::move(*d) : nullptr;
  }

  // Foxglove's client against `address` with `args`; its JSON report.
  json Client(const std::string& address, const std::vector<std::string>& args) {
    const std::string js = testing::SourceDir() + "/tests/js";
    if (!fs::exists(js + "/node_modules/@foxglove/ws-protocol")) {
      ADD_FAILURE() << js << "/node_modules is missing: run scripts/install-deps";
      return json();
    }
    const char* node = std::getenv("LEGD_NODE");
    std::vector<std::string> argv = {node != nullptr ? node : "/usr/bin/node",
                                     js + "/foxglove_client.mjs", "ws://" + address};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = testing::RunCommand(argv, dir_, absl::Seconds(40));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  }

  std::string WriteToken() {
    const std::string path = dir_ + "/token";
    std::ofstream(path) << kToken << "\n";
    fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write);
    return path;
  }

  std::string dir_;
};

TEST_F(FoxgloveIntegrationTest, EveryChannelDecodesWithFoxglovesClient) {
  auto d = Start("");
  ASSERT_NE(d, nullptr);
  ASSERT_THAT(d->foxglove_address(), StartsWith("127.0.0.1:"));
  const json r = Client(d->foxglove_address(), {"--count=3", "--timeout_ms=20000"});
  ASSERT_TRUE(r.is_object());
  EXPECT_FALSE(r.contains("timed_out")) << r.dump();
  EXPECT_EQ(r["subprotocol"], "foxglove.websocket.v1");
  EXPECT_THAT(r["serverInfo"]["name"].get<std::string>(), StartsWith("legd "));
  EXPECT_TRUE(r["serverInfo"]["capabilities"].empty());
  const std::map<std::string, std::string> want = {
      {"/legd/scans", "legd.v1.Scan"},
      {"/legd/leg_clusters", "legd.v1.LegClusterFrame"},
      {"/legd/tracks", "legd.v1.TrackFrame"},
      {"/legd/target_lock", "legd.v1.TargetLock"},
      {"/legd/setpoints", "legd.v1.VelocitySetpoint"},
      {"/legd/status", "legd.v1.ComponentStatus"},
      {"/scan", "foxglove.LaserScan"},
      {"/tf", "foxglove.FrameTransform"},
      {"/people", "foxglove.SceneUpdate"},
      {"/leg_clusters", "foxglove.SceneUpdate"},
      {"/target", "foxglove.SceneUpdate"},
      {"/stop_zone", "foxglove.SceneUpdate"}};
  std::map<std::string, std::string> got;
  for (const json& c : r["channels"]) {
    got[c["topic"]] = c["schemaName"];
    EXPECT_EQ(c["encoding"], "protobuf");
  }
  EXPECT_EQ(got, want);
  for (const auto& [topic, schema] : want) {
    EXPECT_GE(r["topics"][topic]["count"].get<int>(), 3) << topic;
    EXPECT_NE(r["topics"][topic]["last_timestamp_ns"], "0") << topic;
  }
  EXPECT_EQ(r["topics"]["/scan"]["first"]["frame_id"], "laser");
  EXPECT_GT(r["topics"]["/scan"]["first"]["ranges"].size(), 0u);
  EXPECT_EQ(r["topics"]["/tf"]["first"]["parent_frame_id"], "base_link");
  // Each component's state as it is now, sent on subscribing.
  EXPECT_GE(r["topics"]["/legd/status"]["count"].get<int>(), 5);
  EXPECT_TRUE(r["statuses"].empty()) << r["statuses"].dump();
}

TEST_F(FoxgloveIntegrationTest, UnsubscribedChannelsStopWhileOthersGoOn) {
  auto d = Start("");
  ASSERT_NE(d, nullptr);
  const json r = Client(d->foxglove_address(),
                        {"--topics=/legd/scans,/legd/tracks", "--count=15", "--unsubscribe_after=2",
                         "--unsubscribe_topic=/legd/scans", "--timeout_ms=20000"});
  ASSERT_TRUE(r.is_object());
  EXPECT_FALSE(r.contains("timed_out")) << r.dump();
  // At most the one already on its way when the unsubscribe arrived.
  EXPECT_LE(r["after_unsubscribe"].get<int>(), 1);
  EXPECT_LE(r["topics"]["/legd/scans"]["count"].get<int>(), 3);
  EXPECT_GE(r["topics"]["/legd/tracks"]["count"].get<int>(), 15);
}

TEST_F(FoxgloveIntegrationTest, WhoMayConnect) {
  auto d = Start(absl::StrCat("server { require_token_for_streams: true foxglove_allowed_origins: "
                              "\"https://lichtblick.example\" foxglove_max_clients: 2 }\n"),
                 {"--auth_token_file=" + WriteToken()});
  ASSERT_NE(d, nullptr);
  const std::string a = d->foxglove_address();
  const std::vector<std::string> quick = {"--topics=/legd/scans", "--count=1",
                                          "--timeout_ms=15000"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.end(), quick.begin(), quick.end());
    return Client(a, extra);
  };
  // The streams need the token, and so does this.
  json r = with({});
  EXPECT_THAT(r["refused"].get<std::string>(), StartsWith("401")) << r.dump();
  r = with({"--token=wrong-token-wrong-token"});
  EXPECT_THAT(r["refused"].get<std::string>(), StartsWith("401")) << r.dump();
  r = with({absl::StrCat("--token=", kToken)});
  EXPECT_EQ(r["topics"]["/legd/scans"]["count"], 1) << r.dump();
  // Web pages: Foxglove's app and the configured origins only.
  r = with({absl::StrCat("--token=", kToken), "--origin=https://evil.example"});
  EXPECT_THAT(r["refused"].get<std::string>(), HasSubstr("https://evil.example may not open"))
      << r.dump();
  for (const char* origin : {"https://app.foxglove.dev", "https://lichtblick.example"}) {
    r = with({absl::StrCat("--token=", kToken), absl::StrCat("--origin=", origin)});
    EXPECT_EQ(r["topics"]["/legd/scans"]["count"], 1) << origin << r.dump();
  }
  // A name that is not legd's (DNS rebinding).
  r = with({absl::StrCat("--token=", kToken), "--host=evil.example:80"});
  EXPECT_THAT(r["refused"].get<std::string>(), StartsWith("403")) << r.dump();
}

// A raw client that completes the handshake, subscribes to every channel
// and then never reads again.
class StalledClient {
 public:
  explicit StalledClient(const std::string& address,
                         const std::string& key = "dGhlIHNhbXBsZSBub25jZQ==") {
    const size_t colon = address.rfind(':');
    int port = 0;
    if (!absl::SimpleAtoi(address.substr(colon + 1), &port)) return;
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    const int small = 4096;
    setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof(small));
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(static_cast<uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &sa.sin_addr);
    if (connect(fd_, reinterpret_cast<sockaddr*>(&sa), sizeof(sa)) != 0) return;
    Send(absl::StrCat(
        "GET / HTTP/1.1\r\nHost: ", address,
        "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: ", key,
        "\r\nSec-WebSocket-Version: 13\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n"));
    std::string reply;
    char c;
    while (reply.find("\r\n\r\n") == std::string::npos && read(fd_, &c, 1) == 1) reply += c;
    upgraded_ = reply.rfind("HTTP/1.1 101", 0) == 0;
    reply_ = reply;
    if (!upgraded_) return;
    std::string subscribe = R"({"op":"subscribe","subscriptions":[)";
    for (int i = 1; i <= 12; ++i)
      absl::StrAppend(&subscribe, i > 1 ? "," : "", "{\"id\":", i, ",\"channelId\":", i, "}");
    subscribe += "]}";
    // A masked text frame (clients must mask), 16-bit length.
    std::string frame = {static_cast<char>(0x81),
                         static_cast<char>(0x80 | 126),
                         static_cast<char>(subscribe.size() >> 8),
                         static_cast<char>(subscribe.size() & 0xff),
                         1,
                         2,
                         3,
                         4};
    for (size_t i = 0; i < subscribe.size(); ++i)
      frame += static_cast<char>(subscribe[i] ^ (1 + i % 4));
    Send(frame);
  }
  ~StalledClient() {
    if (fd_ >= 0) close(fd_);
  }
  bool upgraded() const { return upgraded_; }
  const std::string& reply() const { return reply_; }

 private:
  void Send(const std::string& s) { (void)!write(fd_, s.data(), s.size()); }
  int fd_ = -1;
  bool upgraded_ = false;
  std::string reply_;
};

TEST_F(FoxgloveIntegrationTest, AClientThatStopsReadingHoldsBackNobody) {
  auto d = Start("server { foxglove_max_clients: 2 }\n");
  ASSERT_NE(d, nullptr);
  StalledClient stalled(d->foxglove_address());
  ASSERT_TRUE(stalled.upgraded());
  // Its subscriptions hold frames for it while its socket fills; the others
  // get theirs all the same, and its slot counts against the limit.
  json r = Client(d->foxglove_address(),
                  {"--topics=/legd/scans,/scan", "--count=40", "--timeout_ms=20000"});
  EXPECT_FALSE(r.contains("timed_out")) << r.dump();
  EXPECT_GE(r["topics"]["/scan"]["count"].get<int>(), 40);
  // Once its socket is full, the stalled client's slots keep only its
  // newest frames: the rest are dropped and counted.
  double dropped = 0;
  for (const absl::Time until = absl::Now() + absl::Seconds(60);
       dropped == 0 && absl::Now() < until;) {
    absl::SleepFor(absl::Milliseconds(250));
    auto metrics =
        testing::HttpGet("http://" + d->metrics_address() + "/metrics", absl::Seconds(5));
    ASSERT_TRUE(metrics.ok()) << metrics.status();
    const std::string key = "\nlegd_foxglove_messages_dropped_total ";
    const size_t at = metrics->find(key);
    ASSERT_NE(at, std::string::npos);
    const size_t from = at + key.size();
    ASSERT_TRUE(
        absl::SimpleAtod(metrics->substr(from, metrics->find('\n', from) - from), &dropped));
  }
  EXPECT_GT(dropped, 0);
  // Still nobody else is held back.
  r = Client(d->foxglove_address(), {"--topics=/scan", "--count=10", "--timeout_ms=10000"});
  EXPECT_GE(r["topics"]["/scan"]["count"].get<int>(), 10) << r.dump();
  // Keys civetweb cannot answer are refused before they take a slot (it
  // would drop the connection without a close, leaving the slot taken).
  for (int i = 0; i < 3; ++i) {
    StalledClient overlong(d->foxglove_address(), std::string(70, 'k'));
    EXPECT_FALSE(overlong.upgraded());
    EXPECT_THAT(overlong.reply(), StartsWith("HTTP/1.1 400")) << overlong.reply();
  }
  StalledClient second(d->foxglove_address());
  StalledClient third(d->foxglove_address());
  EXPECT_TRUE(second.upgraded());
  EXPECT_FALSE(third.upgraded());  // 2 slots: refused before the upgrade
  // And the daemon stops on time with a client that reads nothing.
  d->process().Signal(SIGTERM);
  const auto code = d->process().Wait(absl::Seconds(4));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 0);
}

TEST_F(FoxgloveIntegrationTest, OffWhenTheAddressIsEmpty) {
  auto d = Start("", {"--foxglove_address=none"});
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->foxglove_address(), "");
  auto st = client::LegdClient(d->grpc_address(), absl::Seconds(5)).GetStatus();
  ASSERT_TRUE(st.ok()) << st.status();
  bool found = false;
  for (const auto& c : st->components()) {
    if (c.name() != "foxglove") continue;
    found = true;
    EXPECT_EQ(c.state(), v1::COMPONENT_STATE_DISABLED);
  }
  EXPECT_TRUE(found);
}

}  // namespace
}  // namespace legd
