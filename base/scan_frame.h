#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <vector>

#include "absl/time/time.h"
#include "base/clock.h"
#include "base/laser_scan.h"
#include "base/rigid2.h"

namespace legd {

// A person's position with an identity, in a frame the holder says: the
// ground truth a source annotates (a benchmark bag, the simulation), or a
// tracker's hypothesis when scored against it.
struct PersonPosition {
  int64_t id = 0;
  double x = 0;
  double y = 0;
};

// One scan as a source hands it on, with what is known about it: the unit
// every source (live sensors, recordings, the simulation) delivers and the
// pipeline consumes.
struct ScanFrame {
  LaserScan scan;
  // The scan's time as the source has it: the bag's stamp for a recording,
  // the sensor's time mapped onto the host's (wall) for a live sensor.
  absl::Time bag_time;
  // The sensor in the odometry frame (odometry interpolated at the scan
  // stamp, composed with the static base->laser transform); unset without
  // odometry.
  std::optional<Rigid2> sensor_pose;
  // Annotated people in this scan's laser frame.
  std::vector<PersonPosition> ground_truth;
  // Whether the source annotates people at all (an annotated bag, the
  // simulation): then an empty `ground_truth` means nobody is there and every
  // track is a false positive. A live sensor has no ground truth, and its
  // tracks are nobody's errors.
  bool annotated = false;
  // When the scan's last beam was measured, on this host's clock (live
  // sensors); InfinitePast for recordings, whose stamps are from another
  // day - latency is then measured from when the frame was replayed.
  absl::Time completed_time = absl::InfinitePast();
  // When the scan arrived, on this host's monotonic clock: stamped by the
  // source when the read that completed it returned (live sensors) or when
  // it was handed on (recordings, the simulation). Motion safety ages data
  // from here and from nothing the sensor says. Unset (MonoTime()): the
  // daemon stamps the frame when it receives it.
  MonoTime arrival;
  // The scan period the source configured its sensor for (R2000: 1 /
  // scan_frequency_hz); zero when the source sets none (recordings), and
  // the period is then measured from arrivals.
  absl::Duration nominal_scan_period = absl::ZeroDuration();
};

// When `frame` arrived: its own stamp, or `received` (when the daemon got
// it) for a source that stamped none; never later than `received`.
inline MonoTime ArrivalOf(const ScanFrame& frame, MonoTime received) {
  return frame.arrival == MonoTime() ? received : std::min(frame.arrival, received);
}

}  // namespace legd
