#pragma once

#include <set>
#include <string>

#include "absl/status/status.h"
#include "drivers/bag/ros2_record.h"

namespace legd::bag {

// Reads the messages of `topics` from one file of rosbag2's MCAP storage
// (ROS 2's default since Iron: profile "ros2", schemas named after their
// types, messages in CDR) in log-time order with the vendored
// foxglove/mcap reader. A channel in another encoding than CDR (legd's own
// recordings are protobuf: they replay with mcap://) and any problem the
// reader meets in the file are errors naming it.
absl::Status ReadMcapStorage(const std::string& path, const std::set<std::string>& topics,
                             const Ros2RecordCallback& on_record);

}  // namespace legd::bag
