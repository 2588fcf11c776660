#pragma once

#include <functional>
#include <thread>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"

namespace legd::r2000 {

// Calls `feed` every `period` on its own thread, independent of the data
// path (device-protocols.md §A5: a driver that feeds only while it reads
// lets the watchdog expire whenever the reader stalls). The first failure
// is kept for the session to pick up; feeding goes on regardless.
class WatchdogFeeder {
 public:
  WatchdogFeeder(absl::Duration period, std::function<absl::Status()> feed,
                 const Clock* clock = &HostClock());
  ~WatchdogFeeder();  // stops and joins
  WatchdogFeeder(const WatchdogFeeder&) = delete;
  WatchdogFeeder& operator=(const WatchdogFeeder&) = delete;

  // OK, or the first failed feed.
  absl::Status first_error() const;
  int feeds() const;

 private:
  void Run();
  const absl::Duration period_;
  const Clock* const clock_;
  const MonoTime start_;  // the first feed is a period after this
  const std::function<absl::Status()> feed_;
  mutable legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  absl::Status error_ ABSL_GUARDED_BY(mu_);
  int feeds_ ABSL_GUARDED_BY(mu_) = 0;
  std::thread thread_;
};

}  // namespace legd::r2000
