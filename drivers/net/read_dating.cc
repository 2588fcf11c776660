#include "drivers/net/read_dating.h"

#include <algorithm>

#include "base/status_macros.h"
#include "drivers/net/socket.h"

namespace legd::net {

absl::StatusOr<bool> ReadDating::Look(int fd) {
  const MonoTime before = clock_.Monotonic();
  auto waiting = WaitReadable(fd, absl::ZeroDuration());
  if (waiting.ok() && !*waiting) empty_at_ = before;
  return waiting;
}

absl::StatusOr<bool> ReadDating::AwaitReadable(int fd, absl::Duration poll) {
  auto waiting = Look(fd);
  if (!waiting.ok() || *waiting) return waiting;
  ASSIGN_OR_RETURN(auto readable, WaitReadable(fd, poll));
  // Woken by bytes: they came as the wait ended, and whatever the first
  // read leaves came with them or later.
  if (readable) empty_at_ = clock_.Monotonic();
  return readable;
}

MonoTime ReadDating::Dated(int fd, MonoTime returned, std::optional<absl::Time> kernel_stamp) {
  MonoTime arrival = empty_at_ ? std::min(returned, *empty_at_) : returned;
  // The kernel's stamp is taken only where it is the earlier: mapped across
  // a step of the wall clock it may be off by the step.
  if (kernel_stamp) {
    if (const std::optional<MonoTime> stamped = clock_.MonotonicOfRealtime(*kernel_stamp)) {
      arrival = std::min(arrival, *stamped);
    }
  }
  (void)Look(fd);  // a failed socket is the next read's to report
  return arrival;
}

}  // namespace legd::net
