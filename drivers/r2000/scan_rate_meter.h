#pragma once

#include <deque>

#include "absl/time/time.h"
#include "base/clock.h"

namespace legd::r2000 {

// Scans per second from their arrivals on the monotonic clock, over the
// last `window` (at least the two latest arrivals). Scans that complete in
// one read share its arrival, so arrivals repeat: while the window spans no
// time the rate stays at its last value (0 at first) instead of dividing
// by zero.
class ScanRateMeter {
 public:
  explicit ScanRateMeter(absl::Duration window = absl::Seconds(2)) : window_(window) {}

  void Add(MonoTime arrival);
  void Clear();
  double hz() const { return hz_; }

 private:
  const absl::Duration window_;
  std::deque<MonoTime> arrivals_;
  double hz_ = 0;
};

}  // namespace legd::r2000
