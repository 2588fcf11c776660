#pragma once

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "drivers/bag/annotated_bag.h"

namespace rosbag {
class Bag;
}

namespace legd::bag {

// Writes annotated frames as a ROS 1 bag laid out like the
// leg_tracker_benchmarks bags (data README §1), so LoadAnnotatedBag, legd
// and any ROS user read it: sensor_msgs/LaserScan on /scan (frame "laser"),
// nav_msgs/Odometry odom→base_link on /odom at each scan, a static tf
// base_link→laser (identity: the sensor sits at the base origin), and each
// ground-truth person as a leg_tracker/Person on /ground_truth_people_tracks,
// stamped half a scan period after its scan as the annotation tool does.
class AnnotatedBagWriter {
 public:
  static absl::StatusOr<std::unique_ptr<AnnotatedBagWriter>> Open(const std::string& path,
                                                                  double scan_period_s);
  ~AnnotatedBagWriter();

  absl::Status Write(const ScanFrame& frame);
  // Flushes and closes; also done by the destructor (errors lost there).
  absl::Status Close();

 private:
  AnnotatedBagWriter(std::string path, double scan_period_s);
  const std::string path_;
  const double scan_period_s_;
  std::unique_ptr<rosbag::Bag> bag_;
  uint32_t seq_ = 0;
  bool wrote_tf_ = false;
  double offset_s_ = 0;
};

}  // namespace legd::bag
