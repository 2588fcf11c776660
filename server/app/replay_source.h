#pragma once

#include <functional>
#include <string>
#include <thread>

#include "base/mutex.h"
#include "absl/time/time.h"
#include "drivers/bag/annotated_bag.h"
#include "legd/v1/daemon.pb.h"

namespace legd {

// A scan source: delivers frames (scan, optional odometry pose, optional
// ground truth) on its own thread until stopped. The pipeline cannot tell a
// bag, a capture or a live sensor apart.
class ScanSourceInterface {
 public:
  using FrameCallback = std::function<void(const ScanFrame& frame, size_t index)>;
  // The "source" component's state and a one-line detail.
  using StateCallback = std::function<void(v1::ComponentState state, const std::string& detail)>;

  virtual ~ScanSourceInterface() = default;
  virtual void Start() = 0;
  // Returns promptly, also in the middle of a wait between scans.
  virtual void Stop() = 0;
};

// The thread, stop flag and paced sleeping that recorded-data sources share.
// Subclasses implement Run() and must call Stop() in their destructor (the
// thread uses their members).
class ReplaySource : public ScanSourceInterface {
 public:
  void Start() final;
  void Stop() final;

 protected:
  ReplaySource(FrameCallback on_frame, StateCallback on_state)
      : on_frame_(std::move(on_frame)), on_state_(std::move(on_state)) {}
  virtual void Run() = 0;
  // Sleeps until `t` on the host's monotonic clock (RealClock::SteadyNow);
  // false when stopped meanwhile. Paced on it, a replay neither rushes nor
  // stalls when the wall clock steps.
  bool SleepUntil(MonoTime t);

  const FrameCallback on_frame_;
  const StateCallback on_state_;

 private:
  legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd
