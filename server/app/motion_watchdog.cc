#include "server/app/motion_watchdog.h"

#include <utility>

namespace legd::app {

MotionWatchdog::MotionWatchdog(absl::Duration timeout, std::function<void()> ping,
                               const Clock* clock)
    : timeout_(timeout), ping_(std::move(ping)), clock_(clock), thread_([this] { Run(); }) {}

MotionWatchdog::~MotionWatchdog() { Stop(); }

void MotionWatchdog::Alive(MonoTime now) {
  last_turn_ns_.store(absl::ToInt64Nanoseconds(now.since_epoch()), std::memory_order_relaxed);
}

bool MotionWatchdog::LoopAlive(MonoTime now) const {
  if (shutting_down_.load(std::memory_order_relaxed)) return true;
  const int64_t last = last_turn_ns_.load(std::memory_order_relaxed);
  if (last == INT64_MIN) return false;
  return now - MonoTime::FromEpoch(absl::Nanoseconds(last)) <= max_silence();
}

void MotionWatchdog::ShuttingDown() { shutting_down_.store(true, std::memory_order_relaxed); }

void MotionWatchdog::Stop() {
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  if (thread_.joinable()) thread_.join();
}

void MotionWatchdog::Run() {
  for (;;) {
    // The next check a period after this one began, on the clock.
    const MonoTime now = clock_->Monotonic();
    const MonoTime next = now + ping_every();
    // Outside the lock: a keep-alive held up by its receiver must not hold
    // up Stop() past its own return.
    if (LoopAlive(now)) ping_();
    legd::MutexLock l(&mu_);
    if (mu_.AwaitUntil(absl::Condition(&stop_), next, *clock_)) return;
  }
}

}  // namespace legd::app
