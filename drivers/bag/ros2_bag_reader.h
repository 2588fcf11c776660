#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "drivers/bag/bag_messages.h"

namespace legd::bag {

// Reads `topics` of a rosbag2 recording (a bag directory, or one .db3 or
// .mcap file of it; FindRos2BagFiles) in recording order, its files one
// after another, decoding the CDR of sensor_msgs/msg/LaserScan,
// nav_msgs/msg/Odometry, tf2_msgs/msg/TFMessage, geometry_msgs/msg/PoseArray
// and leg_tracker/msg/Person into `visitor` as ReadBag does for ROS 1. The
// bag time is when the recorder received the message. A scan's sequence
// counts the scans of its topic from 0 (ROS 2 headers have none).
// A chosen topic of another type, a message that does not decode and a
// file its storage cannot read are errors naming the file, the message's
// number, its topic and type.
absl::Status ReadRos2Bag(const std::string& path, const std::vector<std::string>& topics,
                         const BagVisitor& visitor);

}  // namespace legd::bag
