#pragma once

#include <optional>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/clock.h"

namespace legd::net {

// Dates what a reader thread reads from a socket no later than the bytes
// arrived, for ageing what they complete (the motion rule counts from
// arrival). Where the kernel stamped the bytes (StampReceives on TCP and
// UDP), its stamp of the newest bytes in the read bounds them, whenever the
// reader got round to them; it is taken where it is the earlier bound.
// Without it, and beside it: a read's
// own return is late when its bytes were already waiting (the thread was
// running the pipeline on the last scan); those bytes came after the
// socket was last seen empty, so they are dated then. After an idle wait
// the bytes came as the wait ended: they are dated from the wake, and so
// is a burst that takes several reads (dated from before the wait, it
// would age by the whole wait and its setpoint go stale a period early).
//
// Each "seen empty" is dated by a clock reading taken before the look, so
// bytes that land between the two are dated before they came, never after.
// Without a kernel stamp, the one lateness left is the wake's: a thread
// woken by bytes reads the clock a scheduling latency after they came.
//
// Every bound is taken at its earliest and none is raised: not even to the
// last read's date, which may itself be a wake's latency late. So a date
// can run back a little behind the one before (a kernel stamp after a
// wake-dated read); the setpoint guard takes the newer scan's setpoint and
// ages it from that earlier date.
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
  // after AwaitReadable said true, with the kernel's stamp of its newest
  // bytes if it has one (ReceiveStamped). Then looks whether the read left
  // the socket empty.
  MonoTime Dated(int fd, MonoTime returned, std::optional<absl::Time> kernel_stamp = std::nullopt);

 private:
  // Looks at `fd` without waiting: true when bytes wait. When none do, the
  // socket was empty at the clock reading taken just before the look.
  absl::StatusOr<bool> Look(int fd);

  const Clock& clock_;
  std::optional<MonoTime> empty_at_;  // when the socket was last seen with nothing to read
};

}  // namespace legd::net
