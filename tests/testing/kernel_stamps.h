#pragma once

#include <unistd.h>

#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "drivers/net/socket.h"

namespace legd::testing {

// Linux turns receive stamping on for the whole host a moment after the
// first socket asks (a deferred static key), so a process's first packets
// may come unstamped. Sends single bytes from `writer` to `reader` (a
// socket given StampReceives) until one arrives stamped: true within 1 s.
inline bool AwaitKernelStamps(int reader, int writer) {
  for (const absl::Time end = absl::Now() + absl::Seconds(1); absl::Now() < end;
       absl::SleepFor(absl::Milliseconds(1))) {
    char c = 'w';
    if (write(writer, &c, 1) != 1 || !net::WaitReadable(reader, absl::Seconds(1)).value_or(false))
      return false;
    if (net::ReceiveStamped(reader, &c, 1).kernel_stamp) return true;
  }
  return false;
}

}  // namespace legd::testing
