#include "drivers/hokuyo/timestamp_unwrapper.h"

namespace legd::hokuyo {

int64_t TimestampUnwrapper::Unwrap(uint32_t timestamp_ms) {
  timestamp_ms &= kMask;
  if (!have_) {
    have_ = true;
    last_ = timestamp_ms;
    total_ = timestamp_ms;
    return total_;
  }
  int64_t step = static_cast<int64_t>((timestamp_ms - last_) & kMask);
  if (step > static_cast<int64_t>(kMask / 2)) step -= static_cast<int64_t>(kMask) + 1;
  last_ = timestamp_ms;
  total_ += step;
  return total_;
}

}  // namespace legd::hokuyo
