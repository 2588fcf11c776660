#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <thread>

#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"

namespace legd::app {

// Prints one status line per period of `clock`'s monotonic reading on its
// own thread until stopped, at a fixed rate (a late line does not shift the
// next; a backlog is not caught up). The line comes from `make_line`, called
// on that thread. Stop() returns at once, not after the rest of the period.
class Heartbeat {
 public:
  // `clock` must outlive the heartbeat.
  Heartbeat(absl::Duration period, std::function<std::string()> make_line, std::ostream* out,
            const Clock* clock = &HostClock());
  ~Heartbeat();
  void Stop();

 private:
  void Run();

  const absl::Duration period_;
  const Clock* const clock_;
  const MonoTime start_;  // the first line is a period after this
  const std::function<std::string()> make_line_;
  std::ostream* const out_;
  legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd::app
