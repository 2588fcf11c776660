#include "server/recording/split_mcap_writer.h"

#include <errno.h>
#include <unistd.h>

#include <cstring>
#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "base/status_macros.h"
#include "drivers/mcap/mcap_files.h"
#include "server/config/config_loader.h"

namespace legd::recording {
namespace {

mcap::Compression ToMcap(v1::RecordingCompression c) {
  switch (c) {
    case v1::RECORDING_COMPRESSION_LZ4:
      return mcap::Compression::Lz4;
    case v1::RECORDING_COMPRESSION_NONE:
      return mcap::Compression::None;
    default:
      return mcap::Compression::Zstd;
  }
}

absl::Status FromMcap(const mcap::Status& s, const std::string& path) {
  if (s.ok()) return absl::OkStatus();
  return absl::InternalError(absl::StrCat("writing ", path, ": ", s.message));
}

uint64_t Seconds(double s) { return static_cast<uint64_t>(s * 1e9); }

// Whether `later` is at least `span` after `start`. Messages come from
// several threads and may be logged a little before the chunk or split they
// land in began: such a one is not old, whatever unsigned arithmetic says.
bool AtLeast(uint64_t start, uint64_t later, uint64_t span) {
  return later >= start && later - start >= span;
}

}  // namespace

SplitMcapWriter::SplitMcapWriter(v1::RecordingConfig config, std::vector<ChannelSpec> channels)
    : config_(std::move(config)), specs_(std::move(channels)) {
  // Schemas and channels stay registered across the splits: each file
  // repeats them all in its summary.
  for (const ChannelSpec& spec : specs_) {
    mcap::Schema schema(spec.schema_name, "protobuf", spec.schema_data);
    writer_.addSchema(schema);
    mcap::Channel channel(spec.topic, "protobuf", schema.id);
    writer_.addChannel(channel);
    channel_ids_.push_back(channel.id);
  }
}

SplitMcapWriter::~SplitMcapWriter() { Close().IgnoreError(); }

absl::Status SplitMcapWriter::Open() {
  if (config_.path().empty()) return absl::InvalidArgumentError("recording.path is empty");
  RETURN_IF_ERROR(config::CheckRecording(config_));
  if (const auto there = mcap_replay::McapRecordingFiles(config_.path());
      !there.empty() && there.front() != config_.path()) {
    return absl::AlreadyExistsError(
        absl::StrCat("a recording is already at ", config_.path(), " (", there.front(),
                     "): legd does not overwrite one (choose another path)"));
  }
  return StartSplit(0);
}

absl::Status SplitMcapWriter::StartSplit(uint64_t first_log_time_ns) {
  const std::string path = mcap_replay::McapSplitPath(config_.path(), next_index_++);
  if (absl::Status s = sink_.Open(path); !s.ok()) {
    failed_ = true;
    return s;
  }
  mcap::McapWriterOptions options("");
  options.compression = ToMcap(config_.compression());
  options.chunkSize = config_.chunk_size_bytes();
  writer_.open(sink_, options);
  open_ = true;
  split_start_ns_ = first_log_time_ns;
  split_has_messages_ = false;
  chunk_open_ = false;
  ++stats_.files_started;
  stats_.current_path = path;
  return CheckSink();
}

absl::Status SplitMcapWriter::CheckSink() {
  if (sink_.status().ok()) return absl::OkStatus();
  // Nothing more can be written to this file; what is on disk stays
  // readable up to its last complete chunk.
  failed_ = true;
  if (open_) KeepFinished();
  open_ = false;
  writer_.terminate();
  sink_.end();
  CountBytes();
  return sink_.status();
}

absl::Status SplitMcapWriter::Write(size_t channel, uint64_t log_time_ns, uint64_t publish_time_ns,
                                    std::string_view data) {
  if (failed_ || !open_) return absl::FailedPreconditionError("the recording is not open");
  if (channel >= channel_ids_.size())
    return absl::InvalidArgumentError("no such recording channel");
  if (!split_has_messages_) {
    split_has_messages_ = true;
    split_start_ns_ = log_time_ns;
  }
  if (!chunk_open_) {
    chunk_open_ = true;
    chunk_start_ns_ = log_time_ns;
    size_at_chunk_start_ = sink_.size();
  }
  mcap::Message m;
  m.channelId = channel_ids_[channel];
  m.sequence = static_cast<uint32_t>(stats_.messages);
  m.logTime = log_time_ns;
  m.publishTime = publish_time_ns;
  m.data = reinterpret_cast<const std::byte*>(data.data());
  m.dataSize = data.size();
  RETURN_IF_ERROR(FromMcap(writer_.write(m), stats_.current_path));
  RETURN_IF_ERROR(CheckSink());
  ++stats_.messages;
  return AfterWrite(log_time_ns);
}

absl::Status SplitMcapWriter::AfterWrite(uint64_t log_time_ns) {
  bool chunk_written = false;
  if (sink_.size() != size_at_chunk_start_) {
    // The writer closed the chunk before this message (it would have
    // overflowed): the message opened the next one.
    chunk_written = true;
    chunk_start_ns_ = log_time_ns;
    size_at_chunk_start_ = sink_.size();
  }
  if (AtLeast(chunk_start_ns_, log_time_ns, Seconds(config_.chunk_interval_s()))) {
    writer_.closeLastChunk();
    chunk_open_ = false;
    chunk_written = true;
    RETURN_IF_ERROR(CheckSink());
  }
  if (!chunk_written) return absl::OkStatus();
  CountBytes();
  RETURN_IF_ERROR(KeepWithinBudget());
  const bool too_big = sink_.size() >= config_.split_size_bytes();
  const bool too_long = config_.split_duration_s() > 0 &&
                        AtLeast(split_start_ns_, log_time_ns, Seconds(config_.split_duration_s()));
  if (!too_big && !too_long) return absl::OkStatus();
  RETURN_IF_ERROR(FinishSplit());
  RETURN_IF_ERROR(StartSplit(log_time_ns));
  CountBytes();
  return KeepWithinBudget();
}

absl::Status SplitMcapWriter::Tick(uint64_t now_ns) {
  if (!open_ || !chunk_open_ ||
      !AtLeast(chunk_start_ns_, now_ns, Seconds(config_.chunk_interval_s()))) {
    return absl::OkStatus();
  }
  writer_.closeLastChunk();
  chunk_open_ = false;
  RETURN_IF_ERROR(CheckSink());
  CountBytes();
  return KeepWithinBudget();
}

absl::Status SplitMcapWriter::FinishSplit() {
  if (!open_) return absl::OkStatus();
  writer_.close();  // closes the chunk, writes the summary and footer, ends the sink
  open_ = false;
  RETURN_IF_ERROR(CheckSink());
  KeepFinished();
  CountBytes();
  return absl::OkStatus();
}

void SplitMcapWriter::KeepFinished() {
  finished_.emplace_back(stats_.current_path, sink_.size());
  written_before_ += sink_.size();
}

void SplitMcapWriter::CountBytes() {
  uint64_t total = open_ ? sink_.size() : 0;
  for (const auto& f : finished_) total += f.second;
  stats_.bytes_on_disk = total;
  stats_.bytes_written = written_before_ + (open_ ? sink_.size() : 0);
}

absl::Status SplitMcapWriter::KeepWithinBudget() {
  const uint64_t budget = config_.max_total_bytes();
  if (config_.when_full() == v1::RECORDING_WHEN_FULL_DELETE_OLDEST) {
    while (stats_.bytes_on_disk > budget && !finished_.empty()) {
      const auto [path, size] = finished_.front();
      if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
        failed_ = true;
        return absl::InternalError(absl::StrCat(
            "deleting ", path, " to stay within max_total_bytes: ", std::strerror(errno)));
      }
      finished_.pop_front();
      ++stats_.files_deleted;
      CountBytes();
    }
  }
  if (stats_.bytes_on_disk <= budget) return absl::OkStatus();
  // Leave a complete file behind, then refuse more.
  absl::Status finished = FinishSplit();
  failed_ = true;
  if (!finished.ok()) return finished;
  return absl::ResourceExhaustedError(absl::StrCat("the recording reached max_total_bytes (",
                                                   budget, " bytes); its files are kept"));
}

absl::Status SplitMcapWriter::Close() {
  if (!open_) return absl::OkStatus();
  return FinishSplit();
}

}  // namespace legd::recording
