#include "server/rpc/stream_limiter.h"

#include "absl/strings/str_cat.h"
#include "proto/status_details.h"

namespace legd::rpc {

std::unique_ptr<StreamLimiter::Ticket> StreamLimiter::Acquire(const std::string& peer) {
  legd::MutexLock l(&mu_);
  size_t& n = open_[peer];
  if (n >= max_) return nullptr;
  ++n;
  return std::make_unique<Ticket>(this, peer);
}

size_t StreamLimiter::open(const std::string& peer) const {
  legd::MutexLock l(&mu_);
  auto it = open_.find(peer);
  return it == open_.end() ? 0 : it->second;
}

void StreamLimiter::Release(const std::string& peer) {
  legd::MutexLock l(&mu_);
  auto it = open_.find(peer);
  if (it == open_.end()) return;
  if (--it->second == 0) open_.erase(it);
}

absl::Status StreamLimiter::TooManyStreams() const {
  return WithReason(
      absl::ResourceExhaustedError(absl::StrCat(
          "too many streams on this connection (server.max_streams_per_connection = ", max_, ")")),
      kReasonTooManyStreams, {{"max_streams_per_connection", absl::StrCat(max_)}});
}

}  // namespace legd::rpc
