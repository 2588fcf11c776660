#pragma once

#include <map>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "base/mutex.h"

namespace legd::rpc {

// Caps the concurrent streams of one client connection (one peer address),
// so a buggy or hostile client cannot open streams until the daemon runs
// out of memory. Thread-safe.
class StreamLimiter {
 public:
  explicit StreamLimiter(size_t max_per_connection) : max_(max_per_connection) {}

  // Released when destroyed.
  class Ticket {
   public:
    Ticket(StreamLimiter* owner, std::string peer) : owner_(owner), peer_(std::move(peer)) {}
    ~Ticket() { owner_->Release(peer_); }
    Ticket(const Ticket&) = delete;
    Ticket& operator=(const Ticket&) = delete;

   private:
    StreamLimiter* owner_;
    std::string peer_;
  };

  // nullptr when `peer` already holds the maximum.
  std::unique_ptr<Ticket> Acquire(const std::string& peer);

  size_t max_per_connection() const { return max_; }
  // What a stream refused for the limit gets: RESOURCE_EXHAUSTED, reason
  // TOO_MANY_STREAMS.
  absl::Status TooManyStreams() const;
  size_t open(const std::string& peer) const;

 private:
  void Release(const std::string& peer);

  const size_t max_;
  mutable legd::Mutex mu_;
  std::map<std::string, size_t> open_ ABSL_GUARDED_BY(mu_);
};

}  // namespace legd::rpc
