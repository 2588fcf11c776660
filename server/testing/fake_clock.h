#pragma once

#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"

namespace legd::testing {

// A clock that moves only when told to. Advance moves both readings, as
// time passing does; StepWall moves the wall clock alone, as NTP or an
// operator's `date -s` does.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(absl::Time start = absl::FromUnixSeconds(1'700'000'000)) : now_(start) {}
  absl::Time Now() const override {
    legd::MutexLock lock(&mu_);
    return now_;
  }
  MonoTime Monotonic() const override {
    legd::MutexLock lock(&mu_);
    return mono_;
  }
  void Advance(absl::Duration d) {
    legd::MutexLock lock(&mu_);
    now_ += d;
    mono_ += d;
  }
  void StepWall(absl::Duration d) {
    legd::MutexLock lock(&mu_);
    now_ += d;
  }

 private:
  mutable legd::Mutex mu_;
  absl::Time now_ ABSL_GUARDED_BY(mu_);
  // Far from the epoch, so a MonoTime() left unset is never mistaken for now.
  MonoTime mono_ ABSL_GUARDED_BY(mu_) = MonoTime::FromEpoch(absl::Hours(1000));
};

}  // namespace legd::testing
