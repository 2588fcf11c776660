#include "drivers/sick/device_clock.h"

namespace legd::sick {

double DeviceClock::Unwrap(uint32_t device_us) const {
  if (!have_) return static_cast<double>(device_us) * 1e-6;
  // The signed distance modulo 2^32: a counter 1 µs past a wrap is 1 µs
  // after one 1 µs before it, and any gap of less than 35 min either way
  // is taken as such.
  const int64_t d = static_cast<int32_t>(device_us - last_raw_);
  return static_cast<double>(last_unwrapped_us_ + d) * 1e-6;
}

void DeviceClock::Observe(uint32_t transmission_us, absl::Time arrival) {
  const double s = Unwrap(transmission_us);
  last_unwrapped_us_ = have_
                           ? last_unwrapped_us_ + static_cast<int32_t>(transmission_us - last_raw_)
                           : static_cast<int64_t>(transmission_us);
  last_raw_ = transmission_us;
  have_ = true;
  clock_.Observe(s, arrival);
}

absl::Time DeviceClock::ToHost(uint32_t device_us, absl::Time fallback) const {
  if (!have_) return fallback;
  return clock_.ToHost(Unwrap(device_us), fallback);
}

}  // namespace legd::sick
