#pragma once

#include "server/common/mutex.h"
#include "absl/time/time.h"
#include "server/common/clock.h"

namespace legd::testing {

// A clock that moves only when told to.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(absl::Time start = absl::FromUnixSeconds(1'700'000'000)) : now_(start) {}
  absl::Time Now() const override {
    legd::MutexLock lock(&mu_);
    return now_;
  }
  void Advance(absl::Duration d) {
    legd::MutexLock lock(&mu_);
    now_ += d;
  }

 private:
  mutable legd::Mutex mu_;
  absl::Time now_ ABSL_GUARDED_BY(mu_);
};

}  // namespace legd::testing
