#include "server/recording/split_mcap_writer.h"

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "absl/strings/str_cat.h"
#include "drivers/mcap/mcap_files.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "legd/v1/perception_service.pb.h"
#include "server/recording/protobuf_schema.h"
#include "tests/testing/mcap_read.h"
#include "tests/testing/subprocess.h"

namespace legd::recording {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr uint64_t kMs = 1000000;
constexpr uint64_t kT0 = 1700000000000000000ULL;

std::vector<ChannelSpec> TwoChannels() {
  const std::string schema = FileDescriptorSetOf(v1::Scan::descriptor());
  return {{"/a", "legd.v1.Scan", schema}, {"/b", "legd.v1.Scan", schema}};
}

v1::RecordingConfig Config(const std::string& path) {
  v1::RecordingConfig c;
  c.set_path(path);
  c.set_compression(v1::RECORDING_COMPRESSION_ZSTD);
  c.set_chunk_size_bytes(1 << 20);
  c.set_chunk_interval_s(1.0);
  c.set_split_size_bytes(256 << 20);
  c.set_split_duration_s(0);
  c.set_max_total_bytes(1ULL << 32);
  c.set_when_full(v1::RECORDING_WHEN_FULL_DELETE_OLDEST);
  return c;
}

// Uncompressed 16 kB chunks in 64 kB splits within 200 kB: sizes follow
// the payloads.
v1::RecordingConfig SmallSplits(const std::string& path) {
  v1::RecordingConfig c = Config(path);
  c.set_compression(v1::RECORDING_COMPRESSION_NONE);
  c.set_chunk_size_bytes(16 << 10);
  c.set_split_size_bytes(64 << 10);
  c.set_max_total_bytes(200 << 10);
  return c;
}

// A payload that compresses poorly, so file sizes follow message counts.
std::string Payload(uint64_t i, size_t bytes) {
  std::string s(bytes, '\0');
  uint64_t x = i * 2654435761u + 1;
  for (char& c : s) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    c = static_cast<char>(x);
  }
  return s;
}

class SplitMcapWriterTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::MakeTempDir(); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path() const { return dir_ + "/run.mcap"; }
  std::vector<std::string> Files() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
  std::string dir_;
};

TEST_F(SplitMcapWriterTest, WritesEveryMessageWithItsChannelSchemaAndTimes) {
  for (auto compression : {v1::RECORDING_COMPRESSION_ZSTD, v1::RECORDING_COMPRESSION_LZ4,
                           v1::RECORDING_COMPRESSION_NONE}) {
    SCOPED_TRACE(v1::RecordingCompression_Name(compression));
    v1::RecordingConfig c = Config(Path());
    c.set_compression(compression);
    SplitMcapWriter w(c, TwoChannels());
    ASSERT_TRUE(w.Open().ok());
    for (uint64_t i = 0; i < 100; ++i) {
      ASSERT_TRUE(
          w.Write(i % 2, kT0 + i * 20 * kMs, kT0 + i * 20 * kMs - 5 * kMs, Payload(i, 500)).ok());
    }
    ASSERT_TRUE(w.Close().ok());
    EXPECT_EQ(w.stats().messages, 100u);

    const auto got = testing::ReadMcap(dir_ + "/run_0.mcap");
    ASSERT_TRUE(got.has_summary) << ::testing::PrintToString(got.problems);
    EXPECT_TRUE(got.problems.empty()) << ::testing::PrintToString(got.problems);
    ASSERT_EQ(got.messages.size(), 100u);
    EXPECT_EQ(got.channels.at("/a"), "legd.v1.Scan");
    for (uint64_t i = 0; i < 100; ++i) {
      const auto& m = got.messages[i];
      EXPECT_EQ(m.topic, i % 2 == 0 ? "/a" : "/b");
      EXPECT_EQ(m.log_time_ns, kT0 + i * 20 * kMs);
      EXPECT_EQ(m.publish_time_ns, kT0 + i * 20 * kMs - 5 * kMs);
      EXPECT_EQ(m.data, Payload(i, 500));
    }
    fs::remove(dir_ + "/run_0.mcap");
  }
}

// Frames from several threads arrive a little out of order: one logged
// before its chunk or split began neither closes the chunk nor starts a
// split.
TEST_F(SplitMcapWriterTest, AMessageLoggedEarlierThanItsChunkIsNotOld) {
  v1::RecordingConfig c = Config(Path());
  c.set_split_duration_s(10);
  SplitMcapWriter w(c, TwoChannels());
  ASSERT_TRUE(w.Open().ok());
  for (uint64_t i = 0; i < 100; ++i) {
    const uint64_t t = kT0 + i * 10 * kMs;
    ASSERT_TRUE(w.Write(0, t, t, "a").ok());
    ASSERT_TRUE(w.Write(1, t - 3 * kMs, t, "b").ok());
  }
  ASSERT_TRUE(w.Close().ok());
  EXPECT_EQ(w.stats().files_started, 1u);
  const auto got = testing::ReadMcap(dir_ + "/run_0.mcap");
  EXPECT_EQ(got.messages.size(), 200u);
}

TEST_F(SplitMcapWriterTest, RefusesABudgetThatCannotHoldAWholeSplit) {
  v1::RecordingConfig c = SmallSplits(Path());
  c.set_max_total_bytes(144 << 10);  // 64 kB split + 16 kB chunk + 64 kB summary margin, exactly
  SplitMcapWriter fits(c, TwoChannels());
  EXPECT_TRUE(fits.Open().ok());
  ASSERT_TRUE(fits.Close().ok());
  c.set_chunk_size_bytes(1 << 20);
  SplitMcapWriter over(c, TwoChannels());
  const absl::Status s = over.Open();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("must hold one whole split"));
}

TEST_F(SplitMcapWriterTest, RefusesAPathThatIsNotMcapOrCannotBeCreated) {
  SplitMcapWriter not_mcap(Config(dir_ + "/run.bag"), TwoChannels());
  EXPECT_EQ(not_mcap.Open().code(), absl::StatusCode::kInvalidArgument);
  SplitMcapWriter nowhere(Config(dir_ + "/no/such/dir/run.mcap"), TwoChannels());
  const absl::Status s = nowhere.Open();
  EXPECT_EQ(s.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(s.message(), HasSubstr("no/such/dir/run_0.mcap"));
  EXPECT_FALSE(nowhere.Write(0, kT0, kT0, "x").ok());
}

// A copy of the file as it stands is what a reader finds after the writer
// was killed: every chunk older than chunk_interval_s is in it.
TEST_F(SplitMcapWriterTest, AnUnfinishedFileHoldsEveryChunkOlderThanTheInterval) {
  v1::RecordingConfig c = Config(Path());
  c.set_chunk_interval_s(0.1);
  SplitMcapWriter w(c, TwoChannels());
  ASSERT_TRUE(w.Open().ok());
  // 50 messages at 20 ms: 1 s of data, chunks closed every 100 ms.
  for (uint64_t i = 0; i < 50; ++i)
    ASSERT_TRUE(w.Write(0, kT0 + i * 20 * kMs, kT0, Payload(i, 300)).ok());
  fs::copy_file(dir_ + "/run_0.mcap", dir_ + "/killed.mcap");
  const auto killed = testing::ReadMcap(dir_ + "/killed.mcap");
  ASSERT_TRUE(killed.opened);
  EXPECT_FALSE(killed.has_summary);
  // The open chunk began at the last multiple of 100 ms that closed one.
  EXPECT_GE(killed.messages.size(), 45u);
  EXPECT_LT(killed.messages.size(), 50u);
  for (size_t i = 0; i < killed.messages.size(); ++i)
    EXPECT_EQ(killed.messages[i].data, Payload(i, 300));

  // Tick closes the open chunk once it is old, with no new message.
  ASSERT_TRUE(w.Tick(kT0 + 49 * 20 * kMs + 150 * kMs).ok());
  fs::copy_file(dir_ + "/run_0.mcap", dir_ + "/ticked.mcap");
  EXPECT_EQ(testing::ReadMcap(dir_ + "/ticked.mcap").messages.size(), 50u);
}

TEST_F(SplitMcapWriterTest, SplitsBySizeAndByDurationEachFileComplete) {
  v1::RecordingConfig c = Config(Path());
  c.set_compression(v1::RECORDING_COMPRESSION_NONE);
  c.set_chunk_size_bytes(16 << 10);
  c.set_split_size_bytes(64 << 10);
  SplitMcapWriter w(c, TwoChannels());
  ASSERT_TRUE(w.Open().ok());
  for (uint64_t i = 0; i < 200; ++i)
    ASSERT_TRUE(w.Write(i % 2, kT0 + i * kMs, kT0, Payload(i, 1000)).ok());
  ASSERT_TRUE(w.Close().ok());
  const auto files = Files();
  ASSERT_GE(files.size(), 3u);  // 200 kB in 64 kB splits
  size_t total = 0;
  for (size_t k = 0; k < files.size(); ++k) {
    const auto got = testing::ReadMcap(dir_ + "/" + mcap_replay::McapSplitPath("run.mcap", k));
    ASSERT_TRUE(got.has_summary) << k;
    // Every split lists every channel, also one it has no message of.
    EXPECT_EQ(got.channels.size(), 2u);
    for (const auto& m : got.messages) EXPECT_EQ(m.data, Payload(total++, 1000));
  }
  EXPECT_EQ(total, 200u);

  fs::remove_all(dir_);
  fs::create_directories(dir_);
  v1::RecordingConfig d = Config(Path());
  d.set_chunk_interval_s(0.05);
  d.set_split_duration_s(1.0);
  SplitMcapWriter by_time(d, TwoChannels());
  ASSERT_TRUE(by_time.Open().ok());
  for (uint64_t i = 0; i < 250; ++i)
    ASSERT_TRUE(by_time.Write(0, kT0 + i * 20 * kMs, kT0, "m").ok());
  ASSERT_TRUE(by_time.Close().ok());
  // 5 s of messages in 1 s splits.
  EXPECT_EQ(Files().size(), 5u);
  EXPECT_EQ(by_time.stats().files_started, 5u);
}

TEST_F(SplitMcapWriterTest, DeletesTheOldestSplitsToStayWithinTheBudget) {
  v1::RecordingConfig c = SmallSplits(Path());
  SplitMcapWriter w(c, TwoChannels());
  ASSERT_TRUE(w.Open().ok());
  for (uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(w.Write(0, kT0 + i * kMs, kT0, Payload(i, 1000)).ok()) << i;
    uint64_t on_disk = 0;
    for (const auto& e : fs::directory_iterator(dir_)) on_disk += fs::file_size(e.path());
    ASSERT_LE(on_disk, 200u << 10) << i;
  }
  ASSERT_TRUE(w.Close().ok());
  EXPECT_GT(w.stats().files_deleted, 5u);
  // The newest splits are kept, and they are complete.
  const auto files = Files();
  EXPECT_FALSE(fs::exists(dir_ + "/run_0.mcap"));
  const uint64_t last = w.stats().files_started - 1;
  EXPECT_TRUE(fs::exists(dir_ + "/" + mcap_replay::McapSplitPath("run.mcap", last)));
  EXPECT_TRUE(
      testing::ReadMcap(dir_ + "/" + mcap_replay::McapSplitPath("run.mcap", last - 1)).has_summary);
}

TEST_F(SplitMcapWriterTest, StopsAtTheBudgetWhenToldToKeepingCompleteFiles) {
  v1::RecordingConfig c = SmallSplits(Path());
  c.set_when_full(v1::RECORDING_WHEN_FULL_STOP);
  SplitMcapWriter w(c, TwoChannels());
  ASSERT_TRUE(w.Open().ok());
  absl::Status s;
  uint64_t written = 0;
  for (; written < 1000 && s.ok(); ++written)
    s = w.Write(0, kT0 + written * kMs, kT0, Payload(written, 1000));
  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(s.message(), HasSubstr("max_total_bytes"));
  EXPECT_LT(written, 300u);
  EXPECT_FALSE(w.Write(0, kT0 + written * kMs, kT0, "more").ok());
  size_t kept = 0;
  for (const auto& f : Files()) {
    const auto got = testing::ReadMcap(dir_ + "/" + f);
    EXPECT_TRUE(got.has_summary) << f;
    kept += got.messages.size();
  }
  EXPECT_GT(kept, 150u);
}

// A full disk, played by the file-size limit: the error is returned with
// the file's name, nothing crashes, and what was written stays readable.
TEST_F(SplitMcapWriterTest, ReportsAFullDiskAndKeepsWhatWasWritten) {
  struct rlimit before;
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &before), 0);
  struct sigaction ignore = {}, old = {};
  ignore.sa_handler = SIG_IGN;
  ASSERT_EQ(sigaction(SIGXFSZ, &ignore, &old), 0);
  struct rlimit small = before;
  small.rlim_cur = 100 << 10;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);

  v1::RecordingConfig c = Config(Path());
  c.set_compression(v1::RECORDING_COMPRESSION_NONE);
  c.set_chunk_size_bytes(16 << 10);
  SplitMcapWriter w(c, TwoChannels());
  absl::Status s = w.Open();
  uint64_t i = 0;
  for (; i < 1000 && s.ok(); ++i) s = w.Write(0, kT0 + i * kMs, kT0, Payload(i, 1000));
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &before), 0);
  ASSERT_EQ(sigaction(SIGXFSZ, &old, nullptr), 0);

  EXPECT_EQ(s.code(), absl::StatusCode::kResourceExhausted) << s;
  EXPECT_THAT(s.message(), HasSubstr("run_0.mcap"));
  EXPECT_FALSE(w.Write(0, kT0, kT0, "x").ok());
  EXPECT_TRUE(w.Close().ok());  // nothing more to finish
  const auto got = testing::ReadMcap(dir_ + "/run_0.mcap");
  EXPECT_GT(got.messages.size(), 50u);
  for (size_t k = 0; k < got.messages.size(); ++k)
    ASSERT_EQ(got.messages[k].data, Payload(k, 1000));
}

}  // namespace
}  // namespace legd::recording
