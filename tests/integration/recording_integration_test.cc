// legd --record end to end: the real daemon on the simulation, its file
// read by the vendored library and by an independent reader (@mcap/core in
// Node, tests/js), after a clean stop and after SIGKILL.

#include <signal.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "foxglove/LaserScan.pb.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "legd/v1/following_service.pb.h"
#include "legd/v1/perception_service.pb.h"
#include "nlohmann/json.hpp"
#include "tests/testing/daemon_process.h"
#include "tests/testing/mcap_read.h"
#include "tests/testing/subprocess.h"

namespace legd {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

class RecordingIntegrationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir();
    std::ofstream(dir_ + "/legd.conf") << "recording { chunk_interval_s: 0.2 }\n"
                                       << "server { web_address: \"\" foxglove_address: \"\" }\n";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::unique_ptr<testing::DaemonProcess> StartRecording() {
    auto d = testing::DaemonProcess::Start(
        dir_, {"--config=" + dir_ + "/legd.conf", "--record=" + dir_ + "/run.mcap",
               "--lidar=sim://messy_indoor"});
    EXPECT_TRUE(d.ok()) << d.status();
    return d.ok() ? std::move(*d) : nullptr;
  }

  // Waits until the file being written holds `scans` scans in complete
  // chunks (read from a copy, as a reader after a crash would).
  size_t AwaitScans(size_t scans, const std::string& file = "run_0.mcap") {
    const absl::Time until = absl::Now() + absl::Seconds(60);
    size_t seen = 0;
    while (seen < scans && absl::Now() < until) {
      absl::SleepFor(absl::Milliseconds(100));
      std::error_code ec;
      fs::copy_file(dir_ + "/" + file, dir_ + "/copy.mcap", fs::copy_options::overwrite_existing,
                    ec);
      if (!ec) seen = testing::ReadMcap(dir_ + "/copy.mcap").Count("/legd/scans");
    }
    return seen;
  }

  // The file as @mcap/core reads it, decoding every protobuf message.
  json NodeSummary(const std::string& path) {
    const std::string js = testing::SourceDir() + "/tests/js";
    if (!fs::exists(js + "/node_modules/@mcap/core")) {
      ADD_FAILURE() << js << "/node_modules is missing: run scripts/install-deps";
      return json();
    }
    const char* node = std::getenv("LEGD_NODE");
    const auto r = testing::RunCommand(
        {node != nullptr ? node : "/usr/bin/node", js + "/mcap_summary.mjs", path, "--decode"},
        dir_, absl::Seconds(60));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  }

  static const json* Channel(const json& summary, const std::string& topic) {
    for (const json& c : summary["channels"]) {
      if (c["topic"] == topic) return &c;
    }
    return nullptr;
  }

  std::string dir_;
};

TEST_F(RecordingIntegrationTest, AStoppedDaemonLeavesACompleteFileThatFoxglovesReaderDecodes) {
  auto d = StartRecording();
  ASSERT_NE(d, nullptr);
  ASSERT_GE(AwaitScans(20), 20u);
  d->process().Signal(SIGTERM);
  ASSERT_EQ(d->process().Wait(absl::Seconds(30)), 0) << d->process().Stderr();

  const auto ours = testing::ReadMcap(dir_ + "/run_0.mcap");
  ASSERT_TRUE(ours.has_summary) << ::testing::PrintToString(ours.problems);
  // The last setpoint is the zero of the shutdown.
  const auto setpoints = ours.On("/legd/setpoints");
  ASSERT_FALSE(setpoints.empty());
  v1::VelocitySetpoint last;
  ASSERT_TRUE(last.ParseFromString(setpoints.back()->data));
  EXPECT_EQ(last.limit_reason(), v1::LIMIT_REASON_SHUTDOWN);
  EXPECT_EQ(last.linear_mps(), 0);
  EXPECT_EQ(last.angular_radps(), 0);

  const json node = NodeSummary(dir_ + "/run_0.mcap");
  ASSERT_TRUE(node.is_object());
  EXPECT_TRUE(node["indexed"].get<bool>());
  EXPECT_EQ(node["messageCount"].get<size_t>(), ours.messages.size());
  EXPECT_THAT(node["chunkCompression"].dump(), HasSubstr("zstd"));
  for (const char* topic : {"/legd/scans", "/legd/tracks", "/legd/setpoints", "/legd/status",
                            "/scan", "/tf", "/people", "/stop_zone"}) {
    const json* c = Channel(node, topic);
    ASSERT_NE(c, nullptr) << topic;
    EXPECT_EQ((*c)["count"].get<size_t>(), ours.Count(topic)) << topic;
    EXPECT_GT((*c)["decoded"].get<size_t>(), 0u) << topic;
    EXPECT_EQ((*c)["decodeErrors"].get<size_t>(), 0u) << topic;
  }
  EXPECT_EQ((*Channel(node, "/scan"))["schemaName"], "foxglove.LaserScan");
  EXPECT_EQ((*Channel(node, "/people"))["schemaName"], "foxglove.SceneUpdate");
  EXPECT_EQ((*Channel(node, "/tf"))["schemaName"], "foxglove.FrameTransform");
  EXPECT_EQ((*Channel(node, "/legd/scans"))["schemaName"], "legd.v1.Scan");
}

// Record the simulation, replay the file through a second daemon
// (mcap://, four times as fast), and get the same tracks scan for scan.
TEST_F(RecordingIntegrationTest, AReplayedRecordingGivesTheSameTracks) {
  auto d = StartRecording();
  ASSERT_NE(d, nullptr);
  ASSERT_GE(AwaitScans(40), 40u);
  d->process().Signal(SIGTERM);
  ASSERT_EQ(d->process().Wait(absl::Seconds(30)), 0) << d->process().Stderr();

  auto replay = testing::DaemonProcess::Start(
      dir_, {"--config=" + dir_ + "/legd.conf", "--record=" + dir_ + "/replay.mcap",
             "--lidar=mcap://" + dir_ + "/run.mcap?rate=4"});
  ASSERT_TRUE(replay.ok()) << replay.status();
  const absl::Time until = absl::Now() + absl::Seconds(60);
  while ((*replay)->process().Stderr().find("end of recording after") == std::string::npos &&
         absl::Now() < until) {
    absl::SleepFor(absl::Milliseconds(100));
  }
  ASSERT_THAT((*replay)->process().Stderr(), HasSubstr("end of recording after"));
  (*replay)->process().Signal(SIGTERM);
  ASSERT_EQ((*replay)->process().Wait(absl::Seconds(30)), 0);

  const auto original_file = testing::ReadMcap(dir_ + "/run_0.mcap");
  const auto replayed_file = testing::ReadMcap(dir_ + "/replay_0.mcap");
  const auto original = original_file.On("/legd/tracks");
  const auto replayed = replayed_file.On("/legd/tracks");
  ASSERT_EQ(replayed.size(), original.size());
  size_t tracks = 0;
  for (size_t k = 0; k < original.size(); ++k) {
    v1::TrackFrame a, b;
    ASSERT_TRUE(a.ParseFromString(original[k]->data));
    ASSERT_TRUE(b.ParseFromString(replayed[k]->data));
    EXPECT_EQ(a.acquisition_time().seconds(), b.acquisition_time().seconds());
    EXPECT_EQ(a.acquisition_time().nanos(), b.acquisition_time().nanos());
    ASSERT_EQ(a.tracks_size(), b.tracks_size()) << "scan " << k;
    for (int t = 0; t < a.tracks_size(); ++t) {
      EXPECT_EQ(a.tracks(t).id(), b.tracks(t).id());
      EXPECT_NEAR(a.tracks(t).x_m(), b.tracks(t).x_m(), 1e-9);
      EXPECT_NEAR(a.tracks(t).y_m(), b.tracks(t).y_m(), 1e-9);
    }
    tracks += static_cast<size_t>(a.tracks_size());
  }
  EXPECT_GT(tracks, 0u) << "the scenario has people in view";
}

TEST_F(RecordingIntegrationTest, ADaemonKilledWithSigkillLeavesAFileReadToItsLastChunk) {
  auto d = StartRecording();
  ASSERT_NE(d, nullptr);
  ASSERT_GE(AwaitScans(20), 20u);
  d->process().Signal(SIGKILL);
  d->process().Wait(absl::Seconds(10));

  const auto ours = testing::ReadMcap(dir_ + "/run_0.mcap");
  ASSERT_TRUE(ours.opened);
  EXPECT_FALSE(ours.has_summary);
  ASSERT_GE(ours.Count("/legd/scans"), 20u);
  for (const auto* m : ours.On("/legd/scans")) {
    v1::Scan s;
    ASSERT_TRUE(s.ParseFromString(m->data));
    EXPECT_GT(s.ranges_m_size(), 0);
  }
  for (const auto* m : ours.On("/scan")) {
    foxglove::LaserScan s;
    ASSERT_TRUE(s.ParseFromString(m->data));
  }

  const json node = NodeSummary(dir_ + "/run_0.mcap");
  ASSERT_TRUE(node.is_object());
  EXPECT_FALSE(node["indexed"].get<bool>());
  EXPECT_EQ(node["messageCount"].get<size_t>(), ours.messages.size());
  const json* scans = Channel(node, "/legd/scans");
  ASSERT_NE(scans, nullptr);
  EXPECT_EQ((*scans)["decodeErrors"].get<size_t>(), 0u);
}

// legctl record start|status|stop over Daemon.StartRecording and
// StopRecording, with what they refuse.
TEST_F(RecordingIntegrationTest, LegctlStartsAndStopsARecordingAndNothingIsOverwritten) {
  auto d = testing::DaemonProcess::Start(
      dir_, {"--config=" + dir_ + "/legd.conf", "--lidar=sim://messy_indoor"});
  ASSERT_TRUE(d.ok()) << d.status();
  const auto legctl = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {testing::BinaryPath("legctl"), "--address=" + (*d)->grpc_address()});
    return testing::RunCommand(args, dir_);
  };
  EXPECT_THAT(legctl({"record", "status"}).out, HasSubstr("recording IDLE"));
  const std::string path = dir_ + "/live.mcap";
  const auto started = legctl({"record", "start", path});
  ASSERT_EQ(started.exit_code, 0) << started.err;
  EXPECT_THAT(started.out, HasSubstr("recording RECORDING " + path));
  ASSERT_GE(AwaitScans(10, "live_0.mcap"), 10u);
  const auto twice = legctl({"record", "start", dir_ + "/other.mcap"});
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_THAT(twice.err, HasSubstr("already recording"));
  const auto status = legctl({"record", "status", "--json"});
  const json st = json::parse(status.out, nullptr, false);
  ASSERT_TRUE(st.is_object()) << status.out;
  EXPECT_EQ(st["state"], "RECORDING");
  EXPECT_GT(st["messages_total"].get<uint64_t>(), 10u);

  const auto stopped = legctl({"record", "stop"});
  ASSERT_EQ(stopped.exit_code, 0) << stopped.err;
  EXPECT_THAT(stopped.out, HasSubstr("recording STOPPED"));
  EXPECT_TRUE(testing::ReadMcap(dir_ + "/live_0.mcap").has_summary);
  const auto again = legctl({"record", "start", path});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_THAT(again.err, HasSubstr("does not overwrite"));
  const auto relative = legctl({"record", "start", "live2.mcap"});
  EXPECT_EQ(relative.exit_code, 1);
  EXPECT_THAT(relative.err, HasSubstr("absolute"));
  EXPECT_TRUE(testing::ReadMcap(dir_ + "/live_0.mcap").has_summary)
      << "the first recording is intact";
}

TEST_F(RecordingIntegrationTest, ARecordingPathThatCannotBeWrittenStopsStartUpWithTheReason) {
  const auto r = testing::RunCommand(
      {testing::BinaryPath("legd"), "--record=" + dir_ + "/missing/run.mcap", "--lidar=none",
       "--grpc_address=127.0.0.1:0", "--metrics_address=127.0.0.1:0",
       "--web_address=", "--foxglove_address="},
      dir_, absl::Seconds(30));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_THAT(r.err + r.out, HasSubstr("missing/run_0.mcap"));
  const auto bad = testing::RunCommand(
      {testing::BinaryPath("legd"), "--record=" + dir_ + "/run.bag", "--print_config"}, dir_,
      absl::Seconds(30));
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.err, HasSubstr("must end in .mcap"));
}

}  // namespace
}  // namespace legd
