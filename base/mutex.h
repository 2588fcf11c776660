#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "base/clock.h"

namespace legd {

// The project's mutex: the subset of absl::Mutex we use (Lock, Unlock,
// Await* on an absl::Condition), over std::mutex.
//
// Why not absl::Mutex itself: Debian's libabsl is not built with
// -fsanitize=thread, so ThreadSanitizer cannot see the ordering an
// absl::Mutex gives and reports every hand-over through one as a race
// (scripts/test --sanitize=thread). std::mutex is pthread underneath, which
// TSan intercepts, so the same code is checked that ships. The thread-safety
// annotations (ABSL_GUARDED_BY and friends) work as with absl::Mutex.
//
// Conditions are re-evaluated whenever the lock is released, as with
// absl::Mutex: Unlock wakes the waiters, if there are any.
class ABSL_LOCKABLE Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;

  void Lock() ABSL_EXCLUSIVE_LOCK_FUNCTION() { mu_.lock(); }
  void Unlock() ABSL_UNLOCK_FUNCTION() {
    if (waiters_ > 0) changed_.notify_all();
    mu_.unlock();
  }
  void AssertHeld() const ABSL_ASSERT_EXCLUSIVE_LOCK() {}

  // With the lock held: releases it until `cond` holds or `deadline` passes
  // on the host's monotonic clock (RealClock::SteadyNow), then holds it
  // again. Returns whether `cond` holds. There is no wall-clock deadline:
  // one computed before a step of the wall clock (NTP, `date -s`) would
  // stretch or cut the wait by the step.
  bool AwaitUntil(const absl::Condition& cond, MonoTime deadline)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    return AwaitSteady(cond, Steady(deadline.since_epoch()));
  }
  // The same with `deadline` on `clock`'s monotonic reading. A clock that
  // does not follow the host's (a test's FakeClock) is read every
  // millisecond of real time while waiting: advancing it past the deadline
  // ends the wait, and only that does.
  bool AwaitUntil(const absl::Condition& cond, MonoTime deadline, const Clock& clock)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    if (clock.follows_host()) return AwaitUntil(cond, deadline);
    while (clock.Monotonic() < deadline) {
      if (AwaitWithTimeout(cond, absl::Milliseconds(1))) return true;
    }
    return cond.Eval();
  }
  bool AwaitWithTimeout(const absl::Condition& cond, absl::Duration timeout)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    return AwaitSteady(
        cond, timeout >= absl::Hours(24 * 365)
                  ? std::chrono::steady_clock::time_point::max()
                  : std::chrono::steady_clock::now() +
                        absl::ToChronoNanoseconds(std::max(timeout, absl::ZeroDuration())));
  }
  void Await(const absl::Condition& cond) ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    AwaitSteady(cond, std::chrono::steady_clock::time_point::max());
  }

 private:
  using SteadyPoint = std::chrono::steady_clock::time_point;
  // Beyond a year from now is "forever" (and would overflow the chrono
  // arithmetic).
  static SteadyPoint Steady(absl::Duration since_epoch) {
    const absl::Duration now =
        absl::FromChrono(std::chrono::steady_clock::now().time_since_epoch());
    if (since_epoch - now > absl::Hours(24 * 365)) return SteadyPoint::max();
    return SteadyPoint(
        std::chrono::duration_cast<SteadyPoint::duration>(absl::ToChronoNanoseconds(since_epoch)));
  }
  bool AwaitSteady(const absl::Condition& cond, SteadyPoint until)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    std::unique_lock<std::mutex> lock(mu_, std::adopt_lock);
    // Releasing the lock to wait is a release like Unlock: whatever this
    // thread changed while holding it may satisfy another waiter.
    if (waiters_ > 0) changed_.notify_all();
    ++waiters_;
    bool holds = cond.Eval();
    while (!holds) {
      if (until == SteadyPoint::max()) {
        changed_.wait(lock);
      } else if (changed_.wait_until(lock, until) == std::cv_status::timeout) {
        holds = cond.Eval();
        break;
      }
      holds = cond.Eval();
    }
    --waiters_;
    lock.release();  // still held: the caller's lock
    return holds;
  }

  std::mutex mu_;
  std::condition_variable changed_;
  int waiters_ = 0;  // guarded by mu_
};

// Holds a Mutex for its scope.
class ABSL_SCOPED_LOCKABLE MutexLock {
 public:
  explicit MutexLock(Mutex* mu) ABSL_EXCLUSIVE_LOCK_FUNCTION(mu) : mu_(mu) { mu_->Lock(); }
  ~MutexLock() ABSL_UNLOCK_FUNCTION() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

}  // namespace legd
