#pragma once

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "absl/types/span.h"
#include "drivers/bag/bag_messages.h"

namespace legd::bag {

// Decoders of the CDR-serialised ROS 2 messages legd reads from rosbag2
// recordings (the definitions of ROS 2 Humble to Jazzy, unchanged since
// Foxy). Each reads the whole message and fails with DATA_LOSS naming the
// field when the bytes end early, a length runs past them or a value
// cannot be one (a non-finite angle, intensities not one per beam).

// sensor_msgs/msg/LaserScan. ROS 2 headers have no sequence number: the
// scan's `sequence` is left 0 for the caller to count.
struct Ros2LaserScan {
  std::string frame_id;
  LaserScan scan;
};
absl::StatusOr<Ros2LaserScan> DecodeLaserScan(absl::Span<const uint8_t> cdr);

// nav_msgs/msg/Odometry: the child frame's pose in the header's frame.
struct Ros2Odometry {
  absl::Time stamp;
  Pose2d pose;
};
absl::StatusOr<Ros2Odometry> DecodeOdometry(absl::Span<const uint8_t> cdr);

// tf2_msgs/msg/TFMessage, each transform flattened to the plane.
absl::StatusOr<std::vector<Transform2d>> DecodeTfMessage(absl::Span<const uint8_t> cdr);

// geometry_msgs/msg/PoseArray: the poses' positions (training bags).
absl::StatusOr<std::vector<Position2d>> DecodePoseArray(absl::Span<const uint8_t> cdr);

// leg_tracker/msg/Person (geometry_msgs/Pose pose, uint32 id), the ground
// truth of the leg_tracker benchmarks carried over to ROS 2.
absl::StatusOr<PersonRecord> DecodePerson(absl::Span<const uint8_t> cdr);

}  // namespace legd::bag
