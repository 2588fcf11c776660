#pragma once

#include <sys/types.h>

#include <atomic>
#include <functional>
#include <thread>

namespace legd::testing {

// Runs `arrive` on a thread of its own once the thread that made this is
// asleep in poll(2): bytes that come while a reader waits, with no guess
// at how long it takes the reader to get there. Made just before the
// reader's call. `arrive` runs only if the reader blocks within 10 s:
// Arrived() says whether it did.
class ArriveWhileBlocked {
 public:
  explicit ArriveWhileBlocked(std::function<void()> arrive);
  ~ArriveWhileBlocked();  // joins the thread

  // Whether `arrive` ran, once it has returned (joins the thread: the
  // reader wakes as soon as `arrive` sends, before it is done).
  bool Arrived();
  ArriveWhileBlocked(const ArriveWhileBlocked&) = delete;
  ArriveWhileBlocked& operator=(const ArriveWhileBlocked&) = delete;

 private:
  const pid_t reader_;
  std::atomic<bool> arrived_{false};
  std::thread thread_;
};

// Whether thread `tid` of this process sleeps in poll or ppoll now
// (/proc/self/task/TID: state S, syscall poll or ppoll).
bool BlockedInPoll(pid_t tid);

}  // namespace legd::testing
