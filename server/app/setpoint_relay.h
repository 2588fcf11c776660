#pragma once

#include <cstdint>
#include <deque>
#include <thread>

#include "server/common/mutex.h"
#include "server/following/following_listener.h"

namespace legd {

// Hands the setpoints the motion loop sent to the listener (the API's
// publish hub, hundreds of subscribers) on a thread of its own, so the
// motion loop never waits for anyone. Push never blocks: the queue holds
// `capacity` setpoints and, past that, drops the oldest (counted) - the
// newest, the one on the wheels, is always kept and always delivered.
class SetpointRelay {
 public:
  SetpointRelay(following::FollowingListener* listener, size_t capacity = 64);
  ~SetpointRelay();  // Stop()

  void Push(const following::VelocitySetpoint& sent) ABSL_LOCKS_EXCLUDED(mu_);
  // Delivers what is queued, then ends the thread. Idempotent.
  void Stop() ABSL_LOCKS_EXCLUDED(mu_);
  uint64_t dropped() const ABSL_LOCKS_EXCLUDED(mu_);

 private:
  void Run();
  bool Wakes() const ABSL_SHARED_LOCKS_REQUIRED(mu_) { return stop_ || !queue_.empty(); }

  following::FollowingListener* const listener_;
  const size_t capacity_;
  mutable legd::Mutex mu_;
  std::deque<following::VelocitySetpoint> queue_ ABSL_GUARDED_BY(mu_);
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t dropped_ ABSL_GUARDED_BY(mu_) = 0;
  std::thread thread_;
};

}  // namespace legd
