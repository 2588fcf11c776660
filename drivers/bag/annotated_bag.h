#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "base/scan_frame.h"
#include "base/source_uri.h"

namespace legd::bag {

struct AnnotatedDataset {
  std::string path;
  std::string scan_topic;
  std::string frame_id;
  bool has_odometry = false;
  int ground_truth_records = 0;
  std::vector<ScanFrame> frames;
};

// Reads a leg_tracker_benchmarks bag (ROS 1, or the same carried over to
// ROS 2; ReadBag): LaserScans on `scan_topic` (empty: the
// only LaserScan topic, /scan or /scan_base2), /odom, the static transform
// from /tf or /tf_static, and /ground_truth_people_tracks, each record assigned to the last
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
// The same from a parsed bag:// URI.
absl::StatusOr<BagUri> BagUriFrom(const SourceUri& uri);

}  // namespace legd::bag
