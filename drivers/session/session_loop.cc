#include "drivers/session/session_loop.h"

#include <algorithm>

namespace legd::session {

void SessionLoop::Run(const std::function<absl::Status()>& session,
                      const std::function<uint64_t()>& delivered,
                      const std::function<void(const absl::Status&)>& ended) {
  absl::Duration backoff = initial_;
  while (!stopping()) {
    const uint64_t before = delivered();
    {
      legd::MutexLock l(&mu_);
      ++sessions_;
    }
    const absl::Status status = session();
    if (stopping()) break;
    if (delivered() > before) backoff = initial_;
    ended(status);
    legd::MutexLock l(&mu_);
    mu_.AwaitWithTimeout(absl::Condition(&stop_), backoff);
    backoff = std::min(backoff * 2, max_);
  }
}

void SessionLoop::RequestStop() {
  legd::MutexLock l(&mu_);
  stop_ = true;
}

uint64_t SessionLoop::sessions() const {
  legd::MutexLock l(&mu_);
  return sessions_;
}

bool SessionLoop::stopping() const {
  legd::MutexLock l(&mu_);
  return stop_;
}

}  // namespace legd::session
