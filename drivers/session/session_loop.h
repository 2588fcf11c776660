#pragma once

#include <cstdint>
#include <functional>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "base/mutex.h"

namespace legd::session {

// The reconnect loop of a live device driver (R2000, SICK, Hokuyo): one session
// after another until stopped, with an exponential back-off between them
// that starts over after a session that delivered anything (a working
// device that went away is retried at once, a dead one ever more slowly).
class SessionLoop {
 public:
  SessionLoop(absl::Duration backoff_initial, absl::Duration backoff_max)
      : initial_(backoff_initial), max_(backoff_max) {}

  // On the calling thread until RequestStop: runs `session`; unless
  // stopping by then, tells `ended` why it ended and waits out the back-off
  // (or until RequestStop). `delivered` counts what the driver delivered
  // so far (scans): a session that raised it starts the back-off over.
  void Run(const std::function<absl::Status()>& session, const std::function<uint64_t()>& delivered,
           const std::function<void(const absl::Status&)>& ended);
  void RequestStop();
  bool stopping() const;
  // Sessions started so far (1 + reconnects).
  uint64_t sessions() const;

 private:
  const absl::Duration initial_, max_;
  mutable legd::Mutex mu_;
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t sessions_ ABSL_GUARDED_BY(mu_) = 0;
};

}  // namespace legd::session
