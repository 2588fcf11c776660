#include "drivers/r2000/watchdog_feeder.h"

namespace legd::r2000 {

WatchdogFeeder::WatchdogFeeder(absl::Duration period, std::function<absl::Status()> feed,
                               const Clock* clock)
    : period_(period),
      clock_(clock),
      start_(clock->Monotonic()),
      feed_(std::move(feed)),
      thread_([this] { Run(); }) {}

WatchdogFeeder::~WatchdogFeeder() {
  {
    legd::MutexLock l(&mu_);
    stop_ = true;
  }
  thread_.join();
}

absl::Status WatchdogFeeder::first_error() const {
  legd::MutexLock l(&mu_);
  return error_;
}

int WatchdogFeeder::feeds() const {
  legd::MutexLock l(&mu_);
  return feeds_;
}

void WatchdogFeeder::Run() {
  // On the monotonic clock: with a wall-clock deadline, a step back of the
  // wall clock would hold the feeds until the sensor's watchdog stops the
  // data, and a step forward would send a burst of them.
  MonoTime next = start_ + period_;
  for (;;) {
    {
      legd::MutexLock l(&mu_);
      if (mu_.AwaitUntil(absl::Condition(&stop_), next, *clock_)) return;
    }
    next += period_;
    // A feed that took longer than a period (a slow HTTP reply) is not made
    // up for with a burst.
    if (const MonoTime now = clock_->Monotonic(); next < now) next = now;
    // Outside the lock: a feed may take up to the HTTP timeout.
    const absl::Status s = feed_();
    legd::MutexLock l(&mu_);
    ++feeds_;
    if (!s.ok() && error_.ok()) error_ = s;
  }
}

}  // namespace legd::r2000
