#pragma once

#include <cstdint>

namespace legd::hokuyo {

// The sensor's 24-bit millisecond counter (§C6) as a count that does not
// wrap: it wraps every 2^24 ms (4 h 39 min), so each step is taken modulo
// 2^24. A step of more than half the range forward is read as a step back
// (RS, RT and RB zero the counter, §C6): the count goes back by it, and
// whoever maps it to host time sees the clock stepped back, not a scan
// two hours in the future.
class TimestampUnwrapper {
 public:
  static constexpr uint32_t kMask = 0xFFFFFF;

  int64_t Unwrap(uint32_t timestamp_ms);
  void Reset() { have_ = false; }

 private:
  bool have_ = false;
  uint32_t last_ = 0;
  int64_t total_ = 0;
};

}  // namespace legd::hokuyo
