#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "server/common/clock.h"
#include "server/evaluation/clear_mot.h"
#include "server/perception/laser_scan.h"
#include "server/tracking/people_tracker.h"

namespace legd::drivers {

// One scan of an annotated bag with what is known about it.
struct AnnotatedFrame {
  perception::LaserScan scan;
  absl::Time bag_time;
  // The sensor in the odometry frame (odometry interpolated at the scan stamp,
  // composed with the static base->laser transform); unset without odometry.
  std::optional<tracking::SensorPose> sensor_pose;
  // Annotated people in this scan's laser frame.
  std::vector<evaluation::MotObject> ground_truth;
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
inline MonoTime ArrivalOf(const AnnotatedFrame& frame, MonoTime received) {
  return frame.arrival == MonoTime() ? received : std::min(frame.arrival, received);
}

struct AnnotatedDataset {
  std::string path;
  std::string scan_topic;
  std::string frame_id;
  bool has_odometry = false;
  int ground_truth_records = 0;
  std::vector<AnnotatedFrame> frames;
};

// Reads a leg_tracker_benchmarks bag: LaserScans on `scan_topic` (empty: the
// only LaserScan topic, /scan or /scan_base2), /odom, the static transform
// from /tf, and /ground_truth_people_tracks, each record assigned to the last
// scan whose bag time is <= its own (data README §1).
absl::StatusOr<AnnotatedDataset> LoadAnnotatedBag(const std::string& path,
                                                  const std::string& scan_topic = "");

// Parses "bag://PATH[?topic=/scan]" (a bare path is accepted too).
struct BagUri {
  std::string path;
  std::string topic;
  double rate = 1.0;
};
absl::StatusOr<BagUri> ParseBagUri(const std::string& uri);

}  // namespace legd::drivers
