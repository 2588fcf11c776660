#include "server/web/stream_tickets.h"

#include "base/status_macros.h"
#include "server/common/secure_random.h"
#include "server/rpc/auth_policy.h"

namespace legd::web {

StreamTickets::StreamTickets(const Clock* clock, size_t capacity, absl::Duration lifetime)
    : clock_(clock), capacity_(capacity), lifetime_(lifetime) {}

void StreamTickets::DropExpired() {
  // Issued in order with one lifetime, so they expire in order too.
  const MonoTime now = clock_->Monotonic();
  while (!tickets_.empty() && tickets_.front().expires <= now) tickets_.pop_front();
}

absl::StatusOr<std::string> StreamTickets::Issue() {
  ASSIGN_OR_RETURN(auto value, common::SecureRandomHex(16));
  legd::MutexLock l(&mu_);
  DropExpired();
  while (tickets_.size() >= capacity_) tickets_.pop_front();
  tickets_.push_back({value, clock_->Monotonic() + lifetime_});
  return value;
}

bool StreamTickets::Redeem(absl::string_view ticket) {
  if (ticket.empty()) return false;
  legd::MutexLock l(&mu_);
  DropExpired();
  for (auto it = tickets_.begin(); it != tickets_.end(); ++it) {
    // Constant time, so the time taken does not tell how much of a guess
    // was right.
    if (rpc::ConstantTimeEquals(it->value, ticket)) {
      tickets_.erase(it);
      return true;
    }
  }
  return false;
}

}  // namespace legd::web
