#pragma once

#include <optional>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"

namespace legd::net {

// Dates what a reader thread reads from a socket no later than the bytes
// arrived, for ageing what they complete (the motion rule counts from
// arrival). A read's own return is late when its bytes were already
// waiting: the thread was running the pipeline on the last scan. Those
// bytes came after the socket was last seen empty, so they are dated then.
// After an idle wait the bytes came as the wait ended: the socket is taken
// as empty at the wake, so a burst read over several reads is dated from
// the wake, not from before the wait (which would age it by the whole
// wait, and its setpoint go stale a period early).
//
// One per reader: AwaitReadable before each read, Dated after it.
class ReadDating {
 public:
  // `empty_at`: when the socket is known to have been empty (when the data
  // were requested), if known.
  explicit ReadDating(const Clock& clock, std::optional<MonoTime> empty_at = std::nullopt)
      : clock_(clock), empty_at_(empty_at) {}

  // Waits up to `poll` for bytes on `fd`: true when there are some to read.
  absl::StatusOr<bool> AwaitReadable(int fd, absl::Duration poll);

  // The arrival bound of a read from `fd` that returned at `returned`,
  // after AwaitReadable said true. Then looks whether the read left the
  // socket empty.
  MonoTime Dated(int fd, MonoTime returned);

 private:
  const Clock& clock_;
  std::optional<MonoTime> empty_at_;  // when the socket was last seen with nothing to read
  bool was_waiting_ = false;          // the bytes were there before AwaitReadable looked
};

}  // namespace legd::net
