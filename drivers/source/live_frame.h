#pragma once

#include <utility>

#include "absl/time/time.h"
#include "base/clock.h"
#include "base/scan_frame.h"

namespace legd::source {

// A live sensor's scan as a frame: stamped with its arrival on the host's
// monotonic clock (what motion safety ages it by), completed when its last
// beam was measured, and with the scan period the sensor runs at (zero when
// the source does not know it: the period is then measured from arrivals).
inline ScanFrame LiveFrame(LaserScan scan, MonoTime arrival, absl::Duration scan_period) {
  ScanFrame f;
  f.bag_time = scan.acquisition_time;
  f.completed_time =
      scan.acquisition_time +
      absl::Seconds(scan.beam_time_offset_s.empty() ? 0.0 : scan.beam_time_offset_s.back());
  f.arrival = arrival;
  f.nominal_scan_period = scan_period;
  f.scan = std::move(scan);
  return f;
}

}  // namespace legd::source
