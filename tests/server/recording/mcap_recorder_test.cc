#include "server/recording/mcap_recorder.h"

#include <filesystem>

#include "absl/synchronization/notification.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "legd/v1/daemon.pb.h"
#include "proto/config_rules.h"
#include "server/recording/protobuf_schema.h"
#include "server/testing/fake_clock.h"
#include "tests/testing/mcap_read.h"
#include "tests/testing/subprocess.h"

namespace legd::recording {
namespace {

namespace fs = std::filesystem;

class McapRecorderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::MakeTempDir();
    config_.set_path(dir_ + "/run.mcap");
    MaterializeDefaults(&config_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::vector<ChannelSpec> Channels() const {
    return {{"/status", "legd.v1.ComponentStatus",
             FileDescriptorSetOf(v1::ComponentStatus::descriptor())}};
  }
  static McapRecorder::Job Message(uint64_t i) {
    return [i](MessageSink& out) { out.Write(0, 1000 + i, 1000 + i, std::to_string(i)); };
  }

  std::string dir_;
  v1::RecordingConfig config_;
  legd::testing::FakeClock clock_;
  std::unique_ptr<metrics::Registry> metrics_ = metrics::CreateNullRegistry();
  McapRecorder recorder_{&clock_, metrics_.get()};
};

TEST_F(McapRecorderTest, WritesEveryQueuedJobInOrderBeforeStopReturns) {
  ASSERT_TRUE(recorder_.Start(config_, Channels()).ok());
  EXPECT_TRUE(recorder_.recording());
  for (uint64_t i = 0; i < 500; ++i) ASSERT_TRUE(recorder_.Enqueue(16, Message(i)));
  ASSERT_TRUE(recorder_.Stop().ok());
  const McapRecorder::Status s = recorder_.status();
  EXPECT_EQ(s.state, McapRecorder::State::kStopped);
  EXPECT_EQ(s.messages, 500u);
  EXPECT_EQ(s.frames_dropped, 0u);
  EXPECT_FALSE(recorder_.Enqueue(16, Message(0)));  // not recording: not queued, not a drop
  EXPECT_EQ(recorder_.status().frames_dropped, 0u);
  const auto got = testing::ReadMcap(dir_ + "/run_0.mcap");
  ASSERT_EQ(got.messages.size(), 500u);
  for (uint64_t i = 0; i < 500; ++i) EXPECT_EQ(got.messages[i].data, std::to_string(i));
}

TEST_F(McapRecorderTest, AFullQueueDropsAndCountsInsteadOfWaiting) {
  ASSERT_TRUE(recorder_.Start(config_, Channels()).ok());
  // The writer thread is held inside the first job, as by a stalled disk.
  absl::Notification entered, release;
  ASSERT_TRUE(recorder_.Enqueue(16, [&](MessageSink& out) {
    entered.Notify();
    release.WaitForNotification();
    out.Write(0, 1, 1, "first");
  }));
  entered.WaitForNotification();
  const size_t limit = config_.queue_bytes();
  EXPECT_TRUE(recorder_.Enqueue(limit / 2, Message(1)));
  EXPECT_TRUE(recorder_.Enqueue(limit / 2 - 16, Message(2)));
  EXPECT_FALSE(recorder_.Enqueue(limit / 4, Message(3)));
  EXPECT_FALSE(recorder_.Enqueue(limit / 4, Message(4)));
  EXPECT_EQ(recorder_.status().frames_dropped, 2u);
  release.Notify();
  ASSERT_TRUE(recorder_.Stop().ok());
  const auto got = testing::ReadMcap(dir_ + "/run_0.mcap");
  ASSERT_EQ(got.messages.size(), 3u);
  EXPECT_EQ(got.messages[2].data, "2");
}

TEST_F(McapRecorderTest, AWriteErrorEndsTheRecordingAndIsReported) {
  config_.set_max_total_bytes(200 << 10);
  config_.set_split_size_bytes(64 << 10);
  config_.set_chunk_size_bytes(16 << 10);
  config_.set_compression(v1::RECORDING_COMPRESSION_NONE);
  config_.set_when_full(v1::RECORDING_WHEN_FULL_STOP);
  absl::Notification ended;
  absl::Status why;
  ASSERT_TRUE(recorder_
                  .Start(config_, Channels(),
                         [&](const absl::Status& s) {
                           why = s;
                           ended.Notify();
                         })
                  .ok());
  const std::string big(1000, 'x');
  for (uint64_t i = 0; i < 1000 && !ended.HasBeenNotified(); ++i) {
    recorder_.Enqueue(1000, [big, i](MessageSink& out) { out.Write(0, i, i, big); });
  }
  ASSERT_TRUE(ended.WaitForNotificationWithTimeout(absl::Seconds(30)));
  EXPECT_EQ(why.code(), absl::StatusCode::kResourceExhausted);
  const McapRecorder::Status s = recorder_.status();
  EXPECT_EQ(s.state, McapRecorder::State::kFailed);
  EXPECT_EQ(s.error.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_FALSE(recorder_.recording());
  EXPECT_FALSE(recorder_.Enqueue(16, Message(0)));
  EXPECT_EQ(recorder_.Stop().code(), absl::StatusCode::kResourceExhausted);
  // A new recording may begin after a failed one.
  config_.set_path(dir_ + "/next.mcap");
  config_.set_when_full(v1::RECORDING_WHEN_FULL_DELETE_OLDEST);
  ASSERT_TRUE(recorder_.Start(config_, Channels()).ok());
  ASSERT_TRUE(recorder_.Enqueue(16, Message(9)));
  ASSERT_TRUE(recorder_.Stop().ok());
  EXPECT_EQ(testing::ReadMcap(dir_ + "/next_0.mcap").messages.size(), 1u);
}

// The writer closes an idle chunk by the clock, so a killed daemon loses
// at most chunk_interval_s even when frames stop coming.
TEST_F(McapRecorderTest, AnIdleChunkIsWrittenOutWithinTheInterval) {
  config_.set_chunk_interval_s(0.05);
  ASSERT_TRUE(recorder_.Start(config_, Channels()).ok());
  clock_.Advance(absl::Seconds(1));
  const uint64_t now = static_cast<uint64_t>(absl::ToUnixNanos(clock_.Now()));
  ASSERT_TRUE(recorder_.Enqueue(16, [now](MessageSink& out) { out.Write(0, now, now, "lonely"); }));
  clock_.Advance(absl::Seconds(1));
  const absl::Time until = absl::Now() + absl::Seconds(20);
  size_t seen = 0;
  while (seen == 0 && absl::Now() < until) {
    fs::copy_file(dir_ + "/run_0.mcap", dir_ + "/copy.mcap", fs::copy_options::overwrite_existing);
    seen = testing::ReadMcap(dir_ + "/copy.mcap").messages.size();
    if (seen == 0) absl::SleepFor(absl::Milliseconds(10));
  }
  EXPECT_EQ(seen, 1u);
  ASSERT_TRUE(recorder_.Stop().ok());
}

}  // namespace
}  // namespace legd::recording
