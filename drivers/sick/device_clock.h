#pragma once

#include <cstdint>

#include "absl/time/time.h"
#include "drivers/r2000/sensor_clock.h"

namespace legd::sick {

// Maps the device's microsecond counters (LMDscandata's time since
// start-up and time of transmission, u32 µs since power-on that wrap every
// 71.6 min) onto the host's time with the smallest-delay rule of
// r2000::SensorClock: each telegram's transmission time is observed at its
// arrival, and the smallest (arrival - device time) is the offset.
//
// The transmission time is the one observed because it is the device time
// closest to the telegram leaving the device; the scan's own time since
// start-up is then mapped through the same offset. Both counters are
// unwrapped relative to the latest observation, so a wrap between two
// telegrams, or between a scan's start and its transmission, moves nothing.
// A reboot restarts the counters: a new DeviceClock per session (a step
// within one is still followed, as SensorClock follows one).
class DeviceClock {
 public:
  void Observe(uint32_t transmission_us, absl::Time arrival);
  // Host time of a device time; `fallback` before the first observation.
  absl::Time ToHost(uint32_t device_us, absl::Time fallback) const;

 private:
  // The counter as seconds on a line that does not wrap: the latest
  // observation plus the signed distance to it modulo 2^32.
  double Unwrap(uint32_t device_us) const;

  bool have_ = false;
  uint32_t last_raw_ = 0;
  int64_t last_unwrapped_us_ = 0;
  r2000::SensorClock clock_;
};

}  // namespace legd::sick
