#pragma once

#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "legd/v1/recording.pb.h"
#include "mcap/writer.hpp"
#include "server/recording/mcap_file_sink.h"

namespace legd::recording {

// One channel of a recording: its topic and its protobuf schema.
struct ChannelSpec {
  std::string topic;
  std::string schema_name;  // the message type, "legd.v1.Scan"
  std::string schema_data;  // FileDescriptorSetOf(the type)
};

// Writes a recording as split MCAP files (mcap_replay::McapSplitPath), each complete in itself
// (every schema and channel in its summary): chunked and compressed, a chunk closed once it is
// chunk_interval_s old so a killed process loses at most that much, a new split at split_size_bytes
// or split_duration_s, and the recording's files kept within max_total_bytes by deleting the oldest
// or by stopping. Times are the messages' log times, so it is deterministic. Not thread-safe: one
// writer thread owns it (McapRecorder).
//
// Every error is returned and final: RESOURCE_EXHAUSTED for a full disk or
// the budget reached with when_full STOP, the others as the file system
// gave them. Whatever reached the disk before stays readable up to its last
// complete chunk.
class SplitMcapWriter {
 public:
  struct Stats {
    uint64_t messages = 0;
    uint64_t bytes_on_disk = 0;  // this recording's files, as they stand
    uint64_t bytes_written = 0;  // into all its files, deleted ones too
    uint64_t files_started = 0;
    uint64_t files_deleted = 0;
    std::string current_path;
  };

  // `config` validated (config_rules); `config.path` ends in ".mcap".
  SplitMcapWriter(v1::RecordingConfig config, std::vector<ChannelSpec> channels);
  ~SplitMcapWriter();
  SplitMcapWriter(const SplitMcapWriter&) = delete;
  SplitMcapWriter& operator=(const SplitMcapWriter&) = delete;

  // Starts the first split. Errors name the file.
  absl::Status Open();
  // Writes one message on channel `channel` (an index into the specs).
  absl::Status Write(size_t channel, uint64_t log_time_ns, uint64_t publish_time_ns,
                     std::string_view data);
  // Writes out the open chunk if it is chunk_interval_s old at `now_ns`
  // (log-time scale): what bounds the loss while nothing is written.
  absl::Status Tick(uint64_t now_ns);
  // Finishes the current split (summary and footer). Idempotent.
  absl::Status Close();

  const Stats& stats() const { return stats_; }

 private:
  absl::Status StartSplit(uint64_t first_log_time_ns);
  absl::Status FinishSplit();
  absl::Status CheckSink();
  absl::Status KeepWithinBudget();
  absl::Status AfterWrite(uint64_t log_time_ns);
  // The current split is done (finished or failed): it counts on disk
  // until deleted, and in the bytes written for good.
  void KeepFinished();
  void CountBytes();

  const v1::RecordingConfig config_;
  const std::vector<ChannelSpec> specs_;
  mcap::McapWriter writer_;
  McapFileSink sink_;
  std::vector<mcap::ChannelId> channel_ids_;
  bool open_ = false;
  bool failed_ = false;
  uint64_t next_index_ = 0;
  uint64_t split_start_ns_ = 0;
  bool split_has_messages_ = false;
  // The open chunk: when its first message was logged, and the file size
  // when it began (a chunk written out grows the file).
  bool chunk_open_ = false;
  uint64_t chunk_start_ns_ = 0;
  uint64_t size_at_chunk_start_ = 0;
  // Finished splits still on disk, oldest first: path and size.
  std::deque<std::pair<std::string, uint64_t>> finished_;
  uint64_t written_before_ = 0;  // into the splits finished
  Stats stats_;
};

}  // namespace legd::recording
