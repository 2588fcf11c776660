// The Foxglove server in process, fed by a publish hub on a thread of its
// own as the scan thread feeds it, read by Foxglove's client library in
// Node. No gRPC runs here, so the ThreadSanitizer pass checks the server's
// threads (the encoder, the senders, civetweb's workers).

#include "server/foxglove/foxglove_server.h"

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "absl/time/clock.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "proto/config_rules.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/subprocess.h"

namespace legd::foxglove_ws {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

v1::DaemonConfig Defaults() {
  v1::DaemonConfig c;
  legd::MaterializeDefaults(&c);
  return c;
}

class FoxgloveServerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = legd::testing::MakeTempDir();
    FoxgloveServer::Options o;
    o.address = "127.0.0.1:0";
    auto s = FoxgloveServer::Start(o, &feeds_, &auth_, &clock_, metrics_.get());
    ASSERT_TRUE(s.ok()) << s.status();
    server_ = std::move(*s);
    components_.Set("source", v1::COMPONENT_STATE_RUNNING, "sim://");
    publisher_ = std::thread([this] {
      for (uint64_t n = 1; !stop_; ++n) {
        LaserScan scan;
        scan.acquisition_time = clock_.Now();
        scan.angle_min_rad = -1;
        scan.angle_increment_rad = 0.01;
        scan.range_max_m = 30;
        scan.ranges_m.assign(201, 3.0f);
        hub_.OnScan(scan, n, n, Rigid2{}, pipeline::PipelineOutput(), clock_.Now());
        // A state change every ten scans (a running part's new detail is
        // not one).
        if (n % 10 == 0) {
          components_.Set("source",
                          n % 20 == 0 ? v1::COMPONENT_STATE_RUNNING : v1::COMPONENT_STATE_DEGRADED,
                          absl::StrCat(n, " scans"));
        }
        absl::SleepFor(absl::Milliseconds(5));  // a scan thread's pace
      }
    });
  }
  void TearDown() override {
    stop_ = true;
    publisher_.join();
    server_.reset();
    fs::remove_all(dir_);
  }

  json Client(const std::vector<std::string>& args) {
    const std::string js = legd::testing::SourceDir() + "/tests/js";
    const char* node = std::getenv("LEGD_NODE");
    std::vector<std::string> argv = {node != nullptr ? node : "/usr/bin/node",
                                     js + "/foxglove_client.mjs",
                                     "ws://" + server_->listen_address()};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = legd::testing::RunCommand(argv, dir_, absl::Seconds(60));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  }

  std::string dir_;
  legd::testing::FakeClock clock_;
  std::unique_ptr<metrics::Registry> metrics_ = metrics::CreateNullRegistry();
  const v1::DaemonConfig config_ = Defaults();
  daemon::ComponentRegistry components_{&clock_, metrics_.get()};
  rpc::LivePublisher hub_{config_.robot(), config_.following().lock(), &clock_, metrics_.get()};
  recording::ChannelFeeds feeds_{config_, &clock_, &hub_, &components_};
  const rpc::AuthPolicy auth_;
  std::unique_ptr<FoxgloveServer> server_;
  std::atomic<bool> stop_{false};
  std::thread publisher_;
};

TEST_F(FoxgloveServerTest, ClientsGetTheHubsFramesAndTheFeedsRunOnlyWhileOneIsConnected) {
  EXPECT_EQ(hub_.scans().num_subscribers(), 0u);  // nobody connected: nothing computed
  // Two clients at once, each its own subscriptions.
  json a, b;
  std::thread other([&] {
    b = Client({"--topics=/scan,/tf", "--count=20", "--timeout_ms=30000"});
  });
  a = Client({"--topics=/legd/scans,/legd/status", "--count=5", "--timeout_ms=30000"});
  other.join();
  ASSERT_TRUE(a.is_object() && b.is_object());
  EXPECT_FALSE(a.contains("timed_out")) << a.dump();
  EXPECT_FALSE(b.contains("timed_out")) << b.dump();
  EXPECT_GE(a["topics"]["/legd/scans"]["count"].get<int>(), 5);
  EXPECT_GE(a["topics"]["/legd/status"]["count"].get<int>(), 5);
  EXPECT_EQ(a["topics"]["/legd/status"]["first"]["name"], "source");
  EXPECT_GE(b["topics"]["/scan"]["count"].get<int>(), 20);
  EXPECT_FALSE(b["topics"].contains("/legd/scans"));
  // Both gone: the feeds come off the hub.
  const absl::Time until = absl::Now() + absl::Seconds(20);
  while ((server_->clients() > 0 || hub_.scans().num_subscribers() > 0) && absl::Now() < until) {
    absl::SleepFor(absl::Milliseconds(10));
  }
  EXPECT_EQ(server_->clients(), 0u);
  EXPECT_EQ(hub_.scans().num_subscribers(), 0u);
}

}  // namespace
}  // namespace legd::foxglove_ws
