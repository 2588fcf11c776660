#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <thread>

#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"

namespace legd::app {

// Feeds a service manager's watchdog (systemd's WatchdogSec=) from the
// motion loop's progress: the loop marks each turn it completes (Alive),
// and a thread of its own sends the keep-alive every timeout / 4 while the
// last turn is at most timeout / 2 old, both on `clock`'s monotonic reading. A loop stuck
// in a motor write or a deadlock stops the keep-alives within half the
// timeout; systemd then kills legd and restarts it, and the motor
// controller's own serial timeout stops the wheels. The keep-alive's
// system call never runs on the motion loop, which it could hold up.
class MotionWatchdog {
 public:
  // `ping` sends one keep-alive (SystemdNotifier::Watchdog); called on the
  // watchdog's thread, which starts here.
  MotionWatchdog(absl::Duration timeout, std::function<void()> ping, const Clock* clock);
  ~MotionWatchdog();  // Stop()
  MotionWatchdog(const MotionWatchdog&) = delete;
  MotionWatchdog& operator=(const MotionWatchdog&) = delete;

  // The motion loop, after each turn whose motor write returned. Lock-free.
  void Alive(MonoTime now);
  // Whether a keep-alive may go out at `now`: the loop turned since this
  // watchdog was made and at most timeout / 2 before `now`, or the daemon
  // is shutting down.
  bool LoopAlive(MonoTime now) const;
  // From the start of shutdown: the motion loop ends by design, and the
  // keep-alives go on regardless until Stop(), so a clean shutdown is not
  // taken for a hang (systemd's TimeoutStopSec= bounds it instead).
  void ShuttingDown();
  // Ends the thread; no keep-alive after it returns. Idempotent.
  void Stop();

  absl::Duration ping_every() const { return timeout_ / 4; }
  absl::Duration max_silence() const { return timeout_ / 2; }

 private:
  void Run();

  const absl::Duration timeout_;
  const std::function<void()> ping_;
  const Clock* const clock_;
  // The last turn, as nanoseconds since the monotonic clock's epoch;
  // INT64_MIN before the first.
  std::atomic<int64_t> last_turn_ns_{INT64_MIN};
  std::atomic<bool> shutting_down_{false};
  legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  std::thread thread_;
};

}  // namespace legd::app
