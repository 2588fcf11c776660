#pragma once

#include "absl/time/time.h"

namespace legd::r2000 {

// Maps the sensor's free-running clock (packet timestamp_raw) to host time.
// A packet arrives some delay after its first point was measured; the
// smallest (arrival - sensor time) seen is the best estimate of the offset.
// Minima are kept over two alternating windows so that clock drift is
// followed within two windows. An offset more than a second above the
// estimate is the sensor's clock stepped back, and the estimate starts
// afresh from it (a step forward lowers the minimum at once). A sensor
// reboot restarts its clock: use a new SensorClock per session.
class SensorClock {
 public:
  explicit SensorClock(absl::Duration window = absl::Seconds(10)) : window_(window) {}

  void Observe(double sensor_s, absl::Time arrival);
  // Host time of a sensor time; `fallback` before the first observation.
  absl::Time ToHost(double sensor_s, absl::Time fallback) const;

 private:
  static constexpr absl::Duration kStep = absl::Seconds(1);
  absl::Duration window_;
  bool have_ = false;
  absl::Time window_start_;
  absl::Duration current_min_ = absl::InfiniteDuration();
  absl::Duration previous_min_ = absl::InfiniteDuration();
};

}  // namespace legd::r2000
