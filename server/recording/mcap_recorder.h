#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "absl/status/status.h"
#include "base/clock.h"
#include "base/metrics.h"
#include "base/mutex.h"
#include "legd/v1/daemon.pb.h"
#include "legd/v1/recording.pb.h"
#include "server/recording/message_sink.h"
#include "server/recording/split_mcap_writer.h"

namespace legd::recording {

// Records off the scan thread: producers hand over jobs (a frame to turn
// into messages) into a queue bounded by queue_bytes, and one writer thread
// runs them into a SplitMcapWriter. Enqueue never waits: a frame that does
// not fit is dropped and counted, so a slow or full disk never stalls the
// pipeline. A write error (disk full, budget reached with when_full STOP)
// ends the recording, with the error kept for GetStatus. Thread-safe.
class McapRecorder {
 public:
  using Job = MessageJob;

  enum class State { kIdle, kRecording, kStopped, kFailed };
  struct Status {
    State state = State::kIdle;
    std::string path;          // the recording's PATH.mcap
    std::string current_file;  // the split being written
    uint64_t messages = 0;
    uint64_t bytes_on_disk = 0;
    uint64_t bytes_written = 0;   // deleted splits too
    uint64_t files = 0;           // splits started
    uint64_t files_deleted = 0;   // by when_full DELETE_OLDEST
    uint64_t frames_dropped = 0;  // the queue was full
    uint64_t queued_bytes = 0;
    absl::Status error;  // why it failed (kFailed)
  };

  // `clock`: the log times (Tick) of the writer's idle chunk closing.
  McapRecorder(const Clock* clock, metrics::Registry* metrics);
  ~McapRecorder();
  McapRecorder(const McapRecorder&) = delete;
  McapRecorder& operator=(const McapRecorder&) = delete;

  // Called once, on the writer thread, when a recording ends by itself
  // (its error); not when Stop ends it. Must not call Start or Stop.
  using EndCallback = std::function<void(const absl::Status& why)>;

  // Opens the first split (its errors are returned now, naming the file)
  // and starts the writer thread. FAILED_PRECONDITION while recording.
  absl::Status Start(const v1::RecordingConfig& config, std::vector<ChannelSpec> channels,
                     EndCallback on_end = nullptr);
  // Writes what is queued, finishes the file and stops the thread; returns
  // the recording's final status (OK, or the error that ended it). OK and
  // nothing done when not recording.
  absl::Status Stop();

  // Queues `job`, which will write about `bytes`; false when not recording
  // or the queue is full (the frame is dropped and counted).
  bool Enqueue(size_t bytes, Job job);
  bool recording() const;
  Status status() const;

 private:
  struct Queued {
    size_t bytes;
    Job job;
  };
  bool HasWork() const ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return !queue_.empty() || stopping_; }
  void Run();
  // Runs `batch`; the writer's first error, or OK.
  absl::Status Write(std::deque<Queued>* batch);
  void Publish(const absl::Status& error);

  const Clock* clock_;
  metrics::Counter* messages_total_;
  metrics::Counter* bytes_total_;
  metrics::Counter* dropped_total_;
  metrics::Gauge* recording_gauge_;

  // Serialises Start and Stop (the thread and the writer they hand over).
  legd::Mutex control_mu_;
  // Made by Start before the writer thread begins, used only by that
  // thread, and by Stop once it has ended.
  std::unique_ptr<SplitMcapWriter> writer_;
  EndCallback on_end_;
  mutable legd::Mutex mu_;
  uint64_t queue_limit_bytes_ ABSL_GUARDED_BY(mu_) = 0;
  absl::Duration tick_ ABSL_GUARDED_BY(mu_);
  std::deque<Queued> queue_ ABSL_GUARDED_BY(mu_);
  uint64_t queued_bytes_ ABSL_GUARDED_BY(mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  Status status_ ABSL_GUARDED_BY(mu_);
  std::thread thread_;
};

// A time as an MCAP log time: nanoseconds since the Unix epoch, 0 before.
uint64_t LogTimeNs(absl::Time t);

// The status as GetStatus and the recording RPCs report it.
v1::RecordingStatus StatusProto(const McapRecorder::Status& status);

}  // namespace legd::recording
