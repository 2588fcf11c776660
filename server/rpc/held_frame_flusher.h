#pragma once

#include <functional>
#include <thread>

#include "absl/time/time.h"
#include "base/mutex.h"

namespace legd::rpc {

// Runs `flush` every `period` on a thread of its own until destroyed: the
// timer that sends frames a rate-limited stream held back when no newer
// frame comes to carry them (Topic::FlushHeld).
class HeldFrameFlusher {
 public:
  HeldFrameFlusher(std::function<void()> flush, absl::Duration period)
      : flush_(std::move(flush)), period_(period), thread_([this] { Run(); }) {}
  ~HeldFrameFlusher() {
    {
      legd::MutexLock l(&mu_);
      stop_ = true;
    }
    thread_.join();
  }
  HeldFrameFlusher(const HeldFrameFlusher&) = delete;
  HeldFrameFlusher& operator=(const HeldFrameFlusher&) = delete;

 private:
  void Run() {
    legd::MutexLock l(&mu_);
    while (!mu_.AwaitWithTimeout(absl::Condition(&stop_), period_)) {
      mu_.Unlock();
      flush_();
      mu_.Lock();
    }
  }

  const std::function<void()> flush_;
  const absl::Duration period_;
  legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;  // last: it uses the members above
};

}  // namespace legd::rpc
