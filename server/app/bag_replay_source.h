#pragma once

#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"
#include "drivers/bag/annotated_bag.h"

namespace legd {

// Replays a recorded bag as the daemon's LiDAR source, on its own thread:
// scans at their recorded spacing divided by `rate`, each with its odometry
// pose and ground truth. Loading happens on the thread, so Start returns at
// once; `on_state` reports loading, running, finished or the error.
class BagReplaySource {
 public:
  using FrameCallback = std::function<void(const drivers::AnnotatedFrame& frame, size_t index,
                                           const drivers::AnnotatedDataset& dataset)>;
  using StateCallback = std::function<void(bool running, bool failed, const std::string& detail)>;

  BagReplaySource(drivers::BagUri uri, FrameCallback on_frame, StateCallback on_state);
  ~BagReplaySource();

  void Start();
  // Returns promptly even in the middle of a long wait between scans.
  void Stop();

 private:
  void Run();
  bool SleepUntil(absl::Time t);  // false when stopped

  const drivers::BagUri uri_;
  const FrameCallback on_frame_;
  const StateCallback on_state_;
  absl::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd
