#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>

#include "absl/base/thread_annotations.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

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

  // With the lock held: releases it until `cond` holds or `deadline` passes,
  // then holds it again. Returns whether `cond` holds.
  bool AwaitWithDeadline(const absl::Condition& cond, absl::Time deadline)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    // Waits on the steady clock, so a wall-clock step cannot stretch or cut
    // the wait.
    const absl::Duration left = deadline - absl::Now();
    // Beyond a year is "forever" (and would overflow the chrono arithmetic).
    const auto until = left > absl::Hours(24 * 365)
                           ? std::chrono::steady_clock::time_point::max()
                           : std::chrono::steady_clock::now() + absl::ToChronoNanoseconds(
                                                                    std::max(left, absl::ZeroDuration()));
    std::unique_lock<std::mutex> lock(mu_, std::adopt_lock);
    // Releasing the lock to wait is a release like Unlock: whatever this
    // thread changed while holding it may satisfy another waiter.
    if (waiters_ > 0) changed_.notify_all();
    ++waiters_;
    bool holds = cond.Eval();
    while (!holds) {
      if (until == std::chrono::steady_clock::time_point::max()) {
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
  bool AwaitWithTimeout(const absl::Condition& cond, absl::Duration timeout)
      ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    return AwaitWithDeadline(cond, absl::Now() + timeout);
  }
  void Await(const absl::Condition& cond) ABSL_EXCLUSIVE_LOCKS_REQUIRED(this) {
    AwaitWithDeadline(cond, absl::InfiniteFuture());
  }

 private:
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
