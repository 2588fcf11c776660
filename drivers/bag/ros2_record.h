#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "absl/status/status.h"
#include "absl/types/span.h"

namespace legd::bag {

// One stored message of a rosbag2 recording, as its storage plugin holds
// it: valid only during the callback that gets it.
struct Ros2Record {
  const std::string* topic = nullptr;
  const std::string* type = nullptr;  // e.g. "sensor_msgs/msg/LaserScan"
  int64_t time_ns = 0;                // when the recorder received it, ns since the epoch
  uint64_t number = 0;                // 1-based, in the file's order (for errors)
  absl::Span<const uint8_t> data;     // the serialised message
};

// Gets each record of the chosen topics in time order; an error stops the
// reading and is returned.
using Ros2RecordCallback = std::function<absl::Status(const Ros2Record&)>;

}  // namespace legd::bag
