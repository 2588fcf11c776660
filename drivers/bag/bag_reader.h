#pragma once

#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/time/time.h"
#include "server/perception/laser_scan.h"

namespace legd::drivers {

// A 2D point from a geometry_msgs/PoseArray (orientation and z ignored).
struct Position2d {
  double x = 0;
  double y = 0;
};

// Callbacks for the message types legd reads from ROS 1 bags. Each gets the
// topic and the bag (record) time; unset callbacks skip their type.
struct BagVisitor {
  std::function<void(const std::string& topic, absl::Time bag_time, const std::string& frame_id,
                     perception::LaserScan scan)>
      on_scan;
  std::function<void(const std::string& topic, absl::Time bag_time,
                     const std::vector<Position2d>& poses)>
      on_pose_array;
};

// Reads `topics` of a ROS 1 bag in bag order with Debian's rosbag_storage.
// LaserScan ranges are copied as recorded (invalid returns stay as the
// sensor wrote them: NaN, inf or out of [range_min, range_max]). A missing
// file, a corrupt bag or a topic of another type is an error naming the file.
absl::Status ReadBag(const std::string& path, const std::vector<std::string>& topics,
                     const BagVisitor& visitor);

}  // namespace legd::drivers
