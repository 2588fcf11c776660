#include "drivers/mcap/recorded_scans.h"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "drivers/mcap/mcap_files.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "server/model_store/model_file.h"
#include "server/pipeline/perception_pipeline.h"
#include "server/recording/frame_recorder.h"
#include "server/recording/protobuf_schema.h"
#include "server/recording/split_mcap_writer.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/mcap_read.h"
#include "tests/testing/subprocess.h"
#include "tools/eval/dataset_loader.h"

namespace legd::mcap_replay {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

bool SameRange(float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); }

class RecordedScansTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir(); }
  void TearDown() override { fs::remove_all(dir_); }

  v1::RecordingConfig Recording(const std::string& path) {
    v1::RecordingConfig c;
    c.set_path(path);
    MaterializeDefaults(&c);
    return c;
  }
  std::unique_ptr<pipeline::PerceptionPipeline> Pipeline() {
    auto classifier = model_store::LoadLegClassifier(config_.perception().classifier());
    EXPECT_TRUE(classifier.ok()) << classifier.status();
    return std::make_unique<pipeline::PerceptionPipeline>(config_.perception(), config_.tracker(),
                                                          std::move(*classifier));
  }

  std::string dir_;
  v1::DaemonConfig config_ = [] {
    v1::DaemonConfig c;
    MaterializeDefaults(&c);
    return c;
  }();
};

// Record the simulation as the daemon does (pipeline -> publish hub ->
// recorder), replay the file, and get the same scans, poses and tracks.
TEST_F(RecordedScansTest, ARecordedSimulationReplaysToTheSameTracks) {
  auto sim = eval::LoadDataset("sim://messy_indoor?seed=3&duration_s=8");
  ASSERT_TRUE(sim.ok()) << sim.status();
  ASSERT_GT(sim->frames.size(), 100u);

  legd::testing::FakeClock clock;
  auto metrics = metrics::CreateNullRegistry();
  daemon::ComponentRegistry components(&clock, metrics.get());
  rpc::LivePublisher hub(config_.robot(), config_.following().lock(), &clock, metrics.get());
  recording::McapRecorder recorder(&clock, metrics.get());
  recording::FrameRecorder frames(config_, &clock, &hub, &components, &recorder);
  ASSERT_TRUE(frames.Start(Recording(dir_ + "/sim.mcap")).ok());
  std::vector<std::vector<tracking::TrackedPerson>> first_run;
  auto pipeline = Pipeline();
  for (size_t k = 0; k < sim->frames.size(); ++k) {
    const ScanFrame& f = sim->frames[k];
    const pipeline::PipelineOutput out = pipeline->Process(f.scan, f.sensor_pose);
    first_run.push_back(out.people);
    hub.OnScan(f.scan, k + 1, k, f.sensor_pose, out, clock.Now());
    clock.Advance(absl::Milliseconds(50));
  }
  ASSERT_TRUE(frames.Stop().ok());

  auto replay = eval::LoadDataset("mcap://" + dir_ + "/sim.mcap");
  ASSERT_TRUE(replay.ok()) << replay.status();
  ASSERT_EQ(replay->frames.size(), sim->frames.size());
  auto again = Pipeline();
  size_t people = 0;
  for (size_t k = 0; k < sim->frames.size(); ++k) {
    const ScanFrame& a = sim->frames[k];
    const ScanFrame& b = replay->frames[k];
    ASSERT_EQ(a.scan.ranges_m.size(), b.scan.ranges_m.size()) << k;
    for (size_t i = 0; i < a.scan.ranges_m.size(); ++i)
      ASSERT_TRUE(SameRange(a.scan.ranges_m[i], b.scan.ranges_m[i]));
    EXPECT_EQ(a.scan.angle_min_rad, b.scan.angle_min_rad);
    EXPECT_EQ(absl::ToUnixNanos(a.scan.acquisition_time),
              absl::ToUnixNanos(b.scan.acquisition_time));
    ASSERT_EQ(a.sensor_pose.has_value(), b.sensor_pose.has_value());
    if (a.sensor_pose) {
      EXPECT_EQ(a.sensor_pose->x, b.sensor_pose->x);
      EXPECT_EQ(a.sensor_pose->yaw, b.sensor_pose->yaw);
    }
    const pipeline::PipelineOutput out = again->Process(b.scan, b.sensor_pose);
    ASSERT_EQ(out.people.size(), first_run[k].size()) << "scan " << k;
    for (size_t p = 0; p < out.people.size(); ++p) {
      EXPECT_EQ(out.people[p].id, first_run[k][p].id);
      EXPECT_NEAR(out.people[p].x, first_run[k][p].x, 1e-6);
      EXPECT_NEAR(out.people[p].y, first_run[k][p].y, 1e-6);
    }
    people += out.people.size();
  }
  EXPECT_GT(people, 100u) << "the scenario has people to track";

  // The recorded track frames are the first run's.
  const auto file = testing::ReadMcap(dir_ + "/sim_0.mcap");
  const auto tracks = file.On("/legd/tracks");
  ASSERT_EQ(tracks.size(), sim->frames.size());
  for (size_t k = 0; k < tracks.size(); ++k) {
    v1::TrackFrame t;
    ASSERT_TRUE(t.ParseFromString(tracks[k]->data));
    ASSERT_EQ(static_cast<size_t>(t.tracks_size()), first_run[k].size());
  }
}

TEST_F(RecordedScansTest, ReadsASplitRecordingInOrderAndSkipsOtherChannels) {
  v1::RecordingConfig c = Recording(dir_ + "/run.mcap");
  c.set_compression(v1::RECORDING_COMPRESSION_NONE);
  c.set_chunk_size_bytes(8 << 10);
  c.set_split_size_bytes(64 << 10);
  {
    recording::SplitMcapWriter w(c, recording::RecordingChannels(false));
    ASSERT_TRUE(w.Open().ok());
    for (int k = 0; k < 200; ++k) {
      v1::Scan s;
      s.mutable_acquisition_time()->set_seconds(1700000000 + k);
      s.set_angle_increment_rad(0.01);
      s.set_range_max_m(30);
      for (int i = 0; i < 300; ++i) s.add_ranges_m(1.0f + 0.001f * static_cast<float>(k));
      s.mutable_odometry_pose()->set_x_m(k);
      const uint64_t t = static_cast<uint64_t>(k) * 1000000;
      ASSERT_TRUE(w.Write(recording::kScans, t, t, s.SerializeAsString()).ok());
      ASSERT_TRUE(w.Write(recording::kStatus, t, t, "not a scan").ok());
    }
    ASSERT_TRUE(w.Close().ok());
    ASSERT_GE(w.stats().files_started, 3u);
  }
  // The first split deleted by a disk budget: the rest still replay.
  fs::remove(McapSplitPath(dir_ + "/run.mcap", 0));
  auto scans = RecordedScans::Open(dir_ + "/run.mcap");
  ASSERT_TRUE(scans.ok()) << scans.status();
  EXPECT_EQ((*scans)->files().front(), McapSplitPath(dir_ + "/run.mcap", 1));
  int64_t last = -1;
  size_t n = 0;
  for (;;) {
    auto next = (*scans)->Next();
    ASSERT_TRUE(next.ok()) << next.status();
    if (!next->has_value()) break;
    const int64_t x = static_cast<int64_t>((*next)->sensor_pose->x);
    if (last >= 0) {
      EXPECT_EQ(x, last + 1);
    }
    last = x;
    ++n;
  }
  EXPECT_EQ(last, 199);
  EXPECT_GT(n, 100u);
  EXPECT_TRUE((*scans)->problems().empty());
}

TEST_F(RecordedScansTest, BadFilesAndMessagesAreErrorsNamingThem) {
  EXPECT_EQ(RecordedScans::Open(dir_ + "/none.mcap").status().code(), absl::StatusCode::kNotFound);
  std::ofstream(dir_ + "/junk.mcap")
      << "this is not an mcap file, just text long enough to be read";
  const auto junk = RecordedScans::Open(dir_ + "/junk.mcap");
  EXPECT_EQ(junk.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(junk.status().message(), HasSubstr("junk.mcap"));

  v1::RecordingConfig c = Recording(dir_ + "/bad.mcap");
  {
    recording::SplitMcapWriter w(c, recording::RecordingChannels(false));
    ASSERT_TRUE(w.Open().ok());
    v1::Scan fine;
    fine.mutable_acquisition_time()->set_seconds(1700000000);
    fine.set_angle_increment_rad(0.01);
    fine.set_range_max_m(30);
    fine.add_ranges_m(2);
    ASSERT_TRUE(w.Write(recording::kScans, 1, 1, fine.SerializeAsString()).ok());
    v1::Scan wide = fine;  // a fan wider than a turn
    wide.set_angle_increment_rad(1.0);
    for (int i = 0; i < 10; ++i) wide.add_ranges_m(2);
    ASSERT_TRUE(w.Write(recording::kScans, 2, 2, wide.SerializeAsString()).ok());
    ASSERT_TRUE(w.Write(recording::kScans, 3, 3, std::string("\xff\xff\xff", 3)).ok());
    ASSERT_TRUE(w.Close().ok());
  }
  auto scans = RecordedScans::Open(dir_ + "/bad_0.mcap");
  ASSERT_TRUE(scans.ok()) << scans.status();
  ASSERT_TRUE((*scans)->Next().ok());
  const auto wide = (*scans)->Next();
  EXPECT_EQ(wide.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_THAT(wide.status().message(), HasSubstr("bad_0.mcap: message 2"));
  EXPECT_THAT(wide.status().message(), HasSubstr("angle_increment_rad"));
  const auto garbage = (*scans)->Next();
  EXPECT_THAT(std::string(garbage.status().message()), HasSubstr("message 3"));
  EXPECT_THAT(std::string(garbage.status().message()), HasSubstr("is not a legd.v1.Scan"));
}

TEST(McapFilesTest, SplitsAreNumberedAfterTheStem) {
  EXPECT_EQ(McapSplitPath("/data/run.mcap", 0), "/data/run_0.mcap");
  EXPECT_EQ(McapSplitPath("/data/run.mcap", 12), "/data/run_12.mcap");
  const std::string dir = testing::MakeTempDir();
  for (const char* f :
       {"run_2.mcap", "run_3.mcap", "run_5.mcap", "run_x.mcap", "run_04.mcap", "other_1.mcap"}) {
    std::ofstream(dir + "/" + f) << "x";
  }
  // From the oldest kept split while the numbers run on.
  EXPECT_THAT(McapRecordingFiles(dir + "/run.mcap"),
              ::testing::ElementsAre(dir + "/run_2.mcap", dir + "/run_3.mcap"));
  EXPECT_THAT(McapRecordingFiles(dir + "/run_5.mcap"), ::testing::ElementsAre(dir + "/run_5.mcap"));
  EXPECT_TRUE(McapRecordingFiles(dir + "/nothing.mcap").empty());
  fs::remove_all(dir);
}

}  // namespace
}  // namespace legd::mcap_replay
