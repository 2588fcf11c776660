#pragma once

#include <atomic>
#include <deque>
#include <limits>
#include <memory>
#include <mutex>
#include <string>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/metrics.h"
#include "drivers/bag/annotated_bag.h"
#include "legd/v1/config.pb.h"
#include "server/evaluation/benchmark_protocol.h"
#include "server/evaluation/clear_mot.h"
#include "server/pipeline/perception_pipeline.h"

namespace legd::app {

// The daemon's per-scan work on the source thread: runs the pipeline,
// records stage latencies, counts scans and people, and keeps the online
// CLEAR MOT counters on frames from a source that annotates people (a bag
// with ground truth, the simulation; a live sensor's counters stay at 0).
// The counters are the same accumulator and protocol legd-eval uses, so they
// agree with it.
class ScanProcessor {
 public:
  static absl::StatusOr<std::unique_ptr<ScanProcessor>> Create(const v1::DaemonConfig& config,
                                                               const std::string& dataset_path,
                                                               metrics::Registry* metrics);

  // Returns the pipeline's output for whoever acts on it (following).
  pipeline::PipelineOutput Process(const ScanFrame& frame, size_t index) {
    return Process(frame, frame.sensor_pose, index);
  }
  // With the scan's LiDAR at `pose` in the tracker's fixed frame, in place of
  // the frame's own.
  pipeline::PipelineOutput Process(const ScanFrame& frame, const std::optional<Rigid2>& pose,
                                   size_t index);

  uint64_t scans() const { return scans_.load(); }
  // Scans per second over the last 20 scans (by their acquisition times).
  double scan_rate_hz() const;
  // The classifier kind ("default", ...) and its model ("built-in" or the file).
  std::string classifier() const { return classifier_; }
  std::string model() const;
  // Swaps the classifier's model between two scans (any thread): `path`
  // (empty: the running model's own file again, or the built-in one) is
  // read and checked for the running kind first; a file that does not load
  // or holds another kind is refused with its reading's error code and
  // reason, and the running model stays. FAILED_PRECONDITION for the
  // geometric classifier, which has no model. Counted in
  // legd_model_reloads_total{result}.
  // Reloads run one at a time. Not saved: a restart runs the config's model.
  // `previous`, when given, gets the model that ran before.
  absl::Status ReloadModel(const std::string& path, std::string* previous = nullptr);
  // Daemon.UpdateConfig's detection and tracker part, between two scans.
  void UpdateConfig(const v1::PerceptionConfig& perception, const v1::TrackerConfig& tracker);
  uint64_t people() const { return people_.load(); }
  // Running MOTA since start, NaN before any ground truth (or when the
  // protocol ignores false positives).
  double mota() const { return mota_.load(); }
  // The running CLEAR MOT figures; the scan thread only (Process's caller).
  const evaluation::MotSummary& mot_running() const { return last_; }

 private:
  ScanProcessor() = default;
  void CountMot(const ScanFrame& f, size_t index, const pipeline::PipelineOutput& out);

  // Held while a scan runs, so a model swap falls between two scans.
  std::mutex pipeline_mu_;
  std::unique_ptr<pipeline::PerceptionPipeline> pipeline_ ABSL_GUARDED_BY(pipeline_mu_);
  std::string classifier_;
  std::mutex reload_mu_;  // one reload at a time, so the name is the running model's
  mutable std::mutex model_mu_;
  // The running classifier's config: its model_path follows reloads.
  v1::ClassifierConfig running_ ABSL_GUARDED_BY(model_mu_);
  mutable std::mutex rate_mu_;
  std::deque<absl::Time> recent_ ABSL_GUARDED_BY(rate_mu_);
  evaluation::BenchmarkProtocol protocol_;
  std::unique_ptr<evaluation::ClearMotAccumulator> mot_;
  evaluation::MotSummary last_;
  std::atomic<uint64_t> scans_{0};
  std::atomic<uint64_t> people_{0};
  std::atomic<double> mota_{std::numeric_limits<double>::quiet_NaN()};

  metrics::Counter* scans_total_ = nullptr;
  metrics::Histogram* segment_latency_ = nullptr;
  metrics::Histogram* classify_latency_ = nullptr;
  metrics::Histogram* track_latency_ = nullptr;
  metrics::Gauge* people_gauge_ = nullptr;
  metrics::Gauge* clusters_gauge_ = nullptr;
  metrics::Counter* mot_gt_ = nullptr;
  metrics::Counter* mot_matches_ = nullptr;
  metrics::Counter* mot_misses_ = nullptr;
  metrics::Counter* mot_fp_ = nullptr;
  metrics::Counter* mot_switches_ = nullptr;
  metrics::Counter* mot_distance_ = nullptr;
  metrics::Counter* reloads_ok_ = nullptr;
  metrics::Counter* reloads_refused_ = nullptr;
};

}  // namespace legd::app
