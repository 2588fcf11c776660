#pragma once

#include <thread>

#include "absl/time/time.h"
#include "base/mutex.h"
#include "drivers/source/scan_source.h"

namespace legd::source {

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

}  // namespace legd::source
