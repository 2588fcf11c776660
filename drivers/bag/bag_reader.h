#pragma once

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "drivers/bag/bag_messages.h"

namespace legd::bag {

// Reads `topics` of a ROS 1 bag in bag order with Debian's rosbag_storage,
// or of a ROS 2 bag (a rosbag2 directory, .db3 or .mcap file: told apart by
// their first bytes) with ReadRos2Bag.
// LaserScan ranges are copied as recorded (invalid returns stay as the
// sensor wrote them: NaN, inf or out of [range_min, range_max]). A missing
// file, a corrupt bag or a topic of another type is an error naming the file.
absl::Status ReadBag(const std::string& path, const std::vector<std::string>& topics,
                     const BagVisitor& visitor);

}  // namespace legd::bag
