#include "drivers/r2000/sensor_clock.h"

#include <algorithm>

namespace legd::r2000 {

void SensorClock::Observe(double sensor_s, absl::Time arrival) {
  const absl::Duration offset = (arrival - absl::UnixEpoch()) - absl::Seconds(sensor_s);
  // A packet can arrive late, never early: an offset far above the
  // estimate is the sensor's clock stepped back (set, rebooted), not
  // latency. Start afresh from it, or every scan would be stamped that far
  // in the past for two windows.
  if (have_ && offset - std::min(current_min_, previous_min_) > kStep) have_ = false;
  if (!have_ || arrival - window_start_ > window_) {
    previous_min_ = have_ ? current_min_ : offset;
    current_min_ = absl::InfiniteDuration();
    window_start_ = arrival;
    have_ = true;
  }
  current_min_ = std::min(current_min_, offset);
}

absl::Time SensorClock::ToHost(double sensor_s, absl::Time fallback) const {
  if (!have_) return fallback;
  const absl::Duration offset = std::min(current_min_, previous_min_);
  return absl::UnixEpoch() + offset + absl::Seconds(sensor_s);
}

}  // namespace legd::r2000
