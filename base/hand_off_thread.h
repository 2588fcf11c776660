#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <thread>
#include <utility>

#include "base/mutex.h"

namespace legd {

// Hands items from a thread that must never wait (the motion loop) to a
// consumer on a thread of its own: what the consumer does - publish to
// hundreds of subscribers, write a log line to a stderr pipe nobody drains,
// take another component's lock - cannot hold the producer up. Push never
// waits for the consumer: the queue holds `capacity` items and past that
// drops the oldest (counted), so the newest is always kept and always
// delivered. Stop() delivers what is queued, then ends the thread.
template <typename T>
class HandOffThread {
 public:
  explicit HandOffThread(std::function<void(T&)> consume, size_t capacity = 64)
      : consume_(std::move(consume)),
        capacity_(capacity < 1 ? 1 : capacity),
        thread_([this] { Run(); }) {}
  ~HandOffThread() { Stop(); }
  HandOffThread(const HandOffThread&) = delete;
  HandOffThread& operator=(const HandOffThread&) = delete;

  // Ignored after Stop().
  void Push(T item) ABSL_LOCKS_EXCLUDED(mu_) {
    legd::MutexLock l(&mu_);
    if (stop_) return;
    if (queue_.size() >= capacity_) {
      queue_.pop_front();
      ++dropped_;
    }
    queue_.push_back(std::move(item));
  }

  // Idempotent.
  void Stop() ABSL_LOCKS_EXCLUDED(mu_) {
    {
      legd::MutexLock l(&mu_);
      stop_ = true;
    }
    if (thread_.joinable()) thread_.join();
  }

  uint64_t dropped() const ABSL_LOCKS_EXCLUDED(mu_) {
    legd::MutexLock l(&mu_);
    return dropped_;
  }

 private:
  void Run() {
    while (true) {
      T next;
      {
        legd::MutexLock l(&mu_);
        mu_.Await(absl::Condition(this, &HandOffThread::Wakes));
        // Drain before stopping: the last item queued (the shutdown's zero)
        // is delivered too.
        if (queue_.empty()) return;
        next = std::move(queue_.front());
        queue_.pop_front();
      }
      consume_(next);
    }
  }
  bool Wakes() const ABSL_SHARED_LOCKS_REQUIRED(mu_) { return stop_ || !queue_.empty(); }

  const std::function<void(T&)> consume_;
  const size_t capacity_;
  mutable legd::Mutex mu_;
  std::deque<T> queue_ ABSL_GUARDED_BY(mu_);
  bool stop_ ABSL_GUARDED_BY(mu_) = false;
  uint64_t dropped_ ABSL_GUARDED_BY(mu_) = 0;
  std::thread thread_;  // last: it starts once the rest is made
};

}  // namespace legd
