#include "drivers/net/read_dating.h"

#include <algorithm>

#include "drivers/net/socket.h"

namespace legd::net {

absl::StatusOr<bool> ReadDating::AwaitReadable(int fd, absl::Duration poll) {
  auto waiting = WaitReadable(fd, absl::ZeroDuration());
  if (!waiting.ok()) return waiting.status();
  was_waiting_ = *waiting;
  if (was_waiting_) return true;
  empty_at_ = clock_.Monotonic();
  auto readable = WaitReadable(fd, poll);
  if (!readable.ok()) return readable.status();
  // Woken by bytes: whatever the first read leaves came with them or later.
  if (*readable) empty_at_ = clock_.Monotonic();
  return readable;
}

MonoTime ReadDating::Dated(int fd, MonoTime returned) {
  MonoTime arrival = returned;
  if (was_waiting_ && empty_at_) arrival = std::min(arrival, *empty_at_);
  if (auto more = WaitReadable(fd, absl::ZeroDuration()); more.ok() && !*more) empty_at_ = clock_.Monotonic();
  return arrival;
}

}  // namespace legd::net
