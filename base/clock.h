#pragma once

#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <optional>

#include "absl/time/clock.h"
#include "absl/time/time.h"

namespace legd {

// A reading of the host's monotonic clock (std::chrono::steady_clock,
// CLOCK_MONOTONIC on Linux): it never steps when NTP or an operator sets
// the date, and it means nothing outside this process. Every timeout and
// every freshness decision that can move the wheels is taken on it. Its
// own type, not absl::Time, so that a wall-clock or sensor time cannot be
// passed where it is wanted.
class MonoTime {
 public:
  constexpr MonoTime() = default;  // the clock's epoch
  static constexpr MonoTime FromEpoch(absl::Duration since_epoch) { return MonoTime(since_epoch); }
  constexpr absl::Duration since_epoch() const { return d_; }

  friend absl::Duration operator-(MonoTime a, MonoTime b) { return a.d_ - b.d_; }
  friend MonoTime operator+(MonoTime t, absl::Duration d) { return MonoTime(t.d_ + d); }
  friend MonoTime operator-(MonoTime t, absl::Duration d) { return MonoTime(t.d_ - d); }
  MonoTime& operator+=(absl::Duration d) {
    d_ += d;
    return *this;
  }
  friend constexpr bool operator==(MonoTime a, MonoTime b) { return a.d_ == b.d_; }
  friend constexpr bool operator!=(MonoTime a, MonoTime b) { return a.d_ != b.d_; }
  friend constexpr bool operator<(MonoTime a, MonoTime b) { return a.d_ < b.d_; }
  friend constexpr bool operator<=(MonoTime a, MonoTime b) { return a.d_ <= b.d_; }
  friend constexpr bool operator>(MonoTime a, MonoTime b) { return a.d_ > b.d_; }
  friend constexpr bool operator>=(MonoTime a, MonoTime b) { return a.d_ >= b.d_; }

 private:
  constexpr explicit MonoTime(absl::Duration d) : d_(d) {}
  absl::Duration d_;
};

// Anything that needs "now" takes a Clock, so tests drive time by hand.
// Two readings: the wall clock for stamps that people and clients read
// (status, the API, logs), and the monotonic clock for deciding anything
// by elapsed time.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual absl::Time Now() const = 0;
  virtual MonoTime Monotonic() const = 0;
  // Where on this monotonic clock a stamp of the host's CLOCK_REALTIME
  // falls (the kernel stamps received packets on it), if this clock can
  // tell: a clock that does not follow the host's (a test's) cannot.
  virtual std::optional<MonoTime> MonotonicOfRealtime(absl::Time stamp) const {
    (void)stamp;
    return std::nullopt;
  }
  // Whether Monotonic() is the host's steady clock, so that a wait for one
  // of its deadlines can sleep on the host's clock (legd::Mutex::AwaitUntil).
  virtual bool follows_host() const { return false; }
};

// The host's steady time shown as a wall time: the wall clock when this was
// made plus monotonic time since. For stamps that people and clients read
// but that also feed decisions by elapsed time (tracking, the lock's
// timeouts): a step of the wall clock (NTP, `date -s`) moves none of them.
class SteadyWallTime {
 public:
  explicit SteadyWallTime(const Clock& clock) : wall_(clock.Now()), mono_(clock.Monotonic()) {}
  absl::Time At(MonoTime t) const { return wall_ + (t - mono_); }

 private:
  absl::Time wall_;
  MonoTime mono_;
};

// The host's clocks: absl::Now() and std::chrono::steady_clock.
class RealClock final : public Clock {
 public:
  absl::Time Now() const override { return absl::Now(); }
  MonoTime Monotonic() const override { return SteadyNow(); }
  bool follows_host() const override { return true; }
  // The stamp's age on CLOCK_REALTIME, read from the kernel as the stamp
  // was (absl::Now() is extrapolated from the TSC between kernel reads, and
  // can run ahead of the kernel by a step it has not yet seen), taken back
  // from now on the steady clock. Nothing for a stamp from the future or
  // more than a second old: the wall clock stepped since (NTP, `date -s`),
  // and the age means nothing. A step smaller than that between the stamp
  // and now moves the result by the step; callers take it only where it is
  // the earlier time, so a step can make data look older, never younger.
  //
  // Read by the system call itself, past any shim in the process: the
  // stamps are on the kernel's clock whatever an LD_PRELOADed libfaketime
  // (the soak's wall-clock faults) shows the process, and against a faked
  // clock every stamp would look an hour off and be ignored, leaving data
  // dated by a reader's late wake.
  std::optional<MonoTime> MonotonicOfRealtime(absl::Time stamp) const override {
    const MonoTime mono = SteadyNow();
    timespec ts{};
    syscall(SYS_clock_gettime, CLOCK_REALTIME, &ts);
    const absl::Duration age = absl::TimeFromTimespec(ts) - stamp;
    if (age < absl::ZeroDuration() || age > absl::Seconds(1)) return std::nullopt;
    return mono - age;
  }
  static MonoTime SteadyNow() {
    return MonoTime::FromEpoch(
        absl::FromChrono(std::chrono::steady_clock::now().time_since_epoch()));
  }
};

// The host's clocks, shared, for parts whose clock may be left unset (the
// device emulators).
inline const Clock& HostClock() {
  static const RealClock clock;
  return clock;
}

}  // namespace legd
