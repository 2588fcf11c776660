#include "server/recording/mcap_recorder.h"

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "base/status_macros.h"

namespace legd::recording {
namespace {

// Adapts the writer to the jobs; after the first error it writes nothing.
class WriterSink final : public MessageSink {
 public:
  explicit WriterSink(SplitMcapWriter* writer) : writer_(writer) {}
  void Write(size_t channel, uint64_t log_time_ns, uint64_t publish_time_ns,
             std::string_view data) override {
    if (!error_.ok()) return;
    error_ = writer_->Write(channel, log_time_ns, publish_time_ns, data);
  }
  const absl::Status& error() const { return error_; }

 private:
  SplitMcapWriter* writer_;
  absl::Status error_;
};

}  // namespace

McapRecorder::McapRecorder(const Clock* clock, metrics::Registry* metrics)
    : clock_(clock),
      messages_total_(metrics
                          ->NewCounterFamily("legd_recording_messages_total",
                                             "Messages written to MCAP recordings")
                          ->Add({})),
      bytes_total_(metrics
                       ->NewCounterFamily("legd_recording_written_bytes_total",
                                          "Bytes of MCAP recordings written to disk")
                       ->Add({})),
      dropped_total_(
          metrics
              ->NewCounterFamily(
                  "legd_recording_frames_dropped_total",
                  "Frames not recorded because the recording's queue was full (a slow disk)")
              ->Add({})),
      recording_gauge_(
          metrics->NewGaugeFamily("legd_recording_active", "1 while legd records to an MCAP file")
              ->Add({})) {}

McapRecorder::~McapRecorder() { Stop().IgnoreError(); }

absl::Status McapRecorder::Start(const v1::RecordingConfig& config,
                                 std::vector<ChannelSpec> channels, EndCallback on_end) {
  legd::MutexLock control(&control_mu_);
  {
    legd::MutexLock l(&mu_);
    if (status_.state == State::kRecording) {
      return absl::FailedPreconditionError(absl::StrCat("already recording to ", status_.path));
    }
  }
  if (thread_.joinable()) thread_.join();  // a recording that ended by itself
  auto writer = std::make_unique<SplitMcapWriter>(config, std::move(channels));
  RETURN_IF_ERROR(writer->Open());
  writer_ = std::move(writer);
  on_end_ = std::move(on_end);
  {
    legd::MutexLock l(&mu_);
    status_ = Status{};
    status_.state = State::kRecording;
    status_.path = config.path();
    status_.current_file = writer_->stats().current_path;
    status_.files = writer_->stats().files_started;
    queue_limit_bytes_ = config.queue_bytes();
    // The writer wakes at least this often to close an idle chunk.
    tick_ = absl::Seconds(config.chunk_interval_s() / 2);
    stopping_ = false;
  }
  recording_gauge_->Set(1);
  thread_ = std::thread([this] { Run(); });
  return absl::OkStatus();
}

bool McapRecorder::Enqueue(size_t bytes, Job job) {
  legd::MutexLock l(&mu_);
  if (status_.state != State::kRecording || stopping_) return false;
  if (queued_bytes_ + bytes > queue_limit_bytes_) {
    ++status_.frames_dropped;
    dropped_total_->Increment();
    return false;
  }
  queued_bytes_ += bytes;
  queue_.push_back(Queued{bytes, std::move(job)});
  return true;
}

void McapRecorder::Run() {
  for (;;) {
    std::deque<Queued> batch;
    bool stopping;
    {
      legd::MutexLock l(&mu_);
      mu_.AwaitWithTimeout(absl::Condition(this, &McapRecorder::HasWork), tick_);
      batch.swap(queue_);
      stopping = stopping_;
    }
    absl::Status error = Write(&batch);
    if (error.ok()) error = writer_->Tick(LogTimeNs(clock_->Now()));
    if (error.ok() && stopping) error = writer_->Close();
    Publish(error);
    if (!error.ok() && on_end_) on_end_(error);
    if (!error.ok() || stopping) return;
  }
}

absl::Status McapRecorder::Write(std::deque<Queued>* batch) {
  WriterSink sink(writer_.get());
  uint64_t done_bytes = 0;
  for (Queued& q : *batch) {
    q.job(sink);
    done_bytes += q.bytes;
    if (!sink.error().ok()) break;
  }
  legd::MutexLock l(&mu_);
  queued_bytes_ -= std::min(queued_bytes_, done_bytes);
  return sink.error();
}

void McapRecorder::Publish(const absl::Status& error) {
  const SplitMcapWriter::Stats& w = writer_->stats();
  legd::MutexLock l(&mu_);
  messages_total_->Increment(static_cast<double>(w.messages - status_.messages));
  bytes_total_->Increment(static_cast<double>(w.bytes_written - status_.bytes_written));
  status_.bytes_written = w.bytes_written;
  status_.messages = w.messages;
  status_.bytes_on_disk = w.bytes_on_disk;
  status_.files = w.files_started;
  status_.files_deleted = w.files_deleted;
  status_.current_file = w.current_path;
  if (!error.ok()) {
    status_.state = State::kFailed;
    status_.error = error;
    queue_.clear();
    queued_bytes_ = 0;
    recording_gauge_->Set(0);
  } else if (stopping_) {
    status_.state = State::kStopped;
    recording_gauge_->Set(0);
  }
  status_.queued_bytes = queued_bytes_;
}

absl::Status McapRecorder::Stop() {
  legd::MutexLock control(&control_mu_);
  {
    legd::MutexLock l(&mu_);
    if (!thread_.joinable()) return absl::OkStatus();
    stopping_ = true;
  }
  thread_.join();
  legd::MutexLock l(&mu_);
  return status_.error;
}

bool McapRecorder::recording() const {
  legd::MutexLock l(&mu_);
  return status_.state == State::kRecording;
}

McapRecorder::Status McapRecorder::status() const {
  legd::MutexLock l(&mu_);
  Status s = status_;
  s.queued_bytes = queued_bytes_;
  return s;
}

uint64_t LogTimeNs(absl::Time t) {
  return static_cast<uint64_t>(std::max<int64_t>(0, absl::ToUnixNanos(t)));
}

v1::RecordingStatus StatusProto(const McapRecorder::Status& s) {
  v1::RecordingStatus m;
  switch (s.state) {
    case McapRecorder::State::kIdle:
      m.set_state(v1::RECORDING_STATE_IDLE);
      break;
    case McapRecorder::State::kRecording:
      m.set_state(v1::RECORDING_STATE_RECORDING);
      break;
    case McapRecorder::State::kStopped:
      m.set_state(v1::RECORDING_STATE_STOPPED);
      break;
    case McapRecorder::State::kFailed:
      m.set_state(v1::RECORDING_STATE_FAILED);
      break;
  }
  m.set_path(s.path);
  m.set_current_file(s.current_file);
  m.set_messages_total(s.messages);
  m.set_bytes_on_disk(s.bytes_on_disk);
  m.set_bytes_written_total(s.bytes_written);
  m.set_files_total(s.files);
  m.set_files_deleted_total(s.files_deleted);
  m.set_frames_dropped_total(s.frames_dropped);
  if (!s.error.ok()) m.set_error(std::string(s.error.message()));
  return m;
}

}  // namespace legd::recording
