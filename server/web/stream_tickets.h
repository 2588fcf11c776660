#pragma once

#include <cstddef>
#include <deque>
#include <string>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "base/clock.h"
#include "base/mutex.h"

namespace legd::web {

// Single-use tickets that let the page open its WebSocket without putting
// the token in a URL (docs/live-view.md, Security). Browsers cannot set
// headers on a WebSocket, so the page trades its token for a ticket over
// POST /api/stream-ticket, where the token travels in a header and the read
// authorization runs, and then opens /ws?ticket=T. A ticket is spent on
// first use and worthless after its lifetime, so one seen in a log, a proxy
// or the browser's history opens nothing.
//
// Why not the token as the first WebSocket message: legd would then have to
// upgrade unauthenticated connections and close those that never send it,
// and civetweb has no safe way to close a WebSocket from outside its own
// worker; a ticket is checked before the upgrade, so a refused client never
// holds a worker or a viewer slot.
class StreamTickets {
 public:
  // At most `capacity` tickets outstanding (the oldest is dropped for a new
  // one), each valid for `lifetime` on `clock`'s monotonic reading.
  StreamTickets(const Clock* clock, size_t capacity, absl::Duration lifetime);

  // A fresh ticket: 128 bits from the kernel's CSPRNG, in hex.
  absl::StatusOr<std::string> Issue();
  // Whether `ticket` was issued, is unspent and unexpired; spends it.
  bool Redeem(absl::string_view ticket);

 private:
  struct Ticket {
    std::string value;
    MonoTime expires;
  };
  void DropExpired() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);

  const Clock* clock_;
  const size_t capacity_;
  const absl::Duration lifetime_;
  legd::Mutex mu_;
  std::deque<Ticket> tickets_ ABSL_GUARDED_BY(mu_);  // oldest first
};

}  // namespace legd::web
