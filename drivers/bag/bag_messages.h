#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "absl/time/time.h"
#include "base/laser_scan.h"

namespace legd::bag {

// A 2D point from a geometry_msgs/PoseArray (orientation and z ignored).
struct Position2d {
  double x = 0;
  double y = 0;
};

// A planar pose: position in metres, heading in radians.
struct Pose2d {
  double x = 0;
  double y = 0;
  double yaw = 0;
};

// One transform of a tf2_msgs/TFMessage, flattened to the plane.
struct Transform2d {
  std::string parent_frame;
  std::string child_frame;
  absl::Time stamp;
  Pose2d pose;
};

// One leg_tracker/Person record: an annotated person position and id.
struct PersonRecord {
  uint32_t id = 0;
  double x = 0;
  double y = 0;
};

// Callbacks for the message types legd reads from ROS 1 and ROS 2 bags. Each gets the
// topic and the bag (record) time; unset callbacks skip their type.
struct BagVisitor {
  std::function<void(const std::string& topic, absl::Time bag_time, const std::string& frame_id,
                     LaserScan scan)>
      on_scan;
  std::function<void(const std::string& topic, absl::Time bag_time,
                     const std::vector<Position2d>& poses)>
      on_pose_array;
  // nav_msgs/Odometry: the child frame's pose in the odometry frame.
  std::function<void(const std::string& topic, absl::Time bag_time, absl::Time stamp,
                     const Pose2d& pose)>
      on_odometry;
  std::function<void(const std::string& topic, absl::Time bag_time,
                     const std::vector<Transform2d>& transforms)>
      on_transforms;
  // leg_tracker/Person (no header; read from its serialised bytes: 7 float64
  // of the pose, then a uint32 id).
  std::function<void(const std::string& topic, absl::Time bag_time, const PersonRecord& person)>
      on_person;
};

// Heading of a quaternion about z (the planar part of the rotation).
inline double QuaternionYaw(double qx, double qy, double qz, double qw) {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

// A LaserScan's per-beam times from its time_increment (none when it is 0,
// as many drivers leave it).
inline void SetBeamTimes(float time_increment_s, LaserScan* scan) {
  scan->beam_time_offset_s.clear();
  if (time_increment_s == 0) return;
  scan->beam_time_offset_s.resize(scan->ranges_m.size());
  for (size_t i = 0; i < scan->ranges_m.size(); ++i) {
    scan->beam_time_offset_s[i] = static_cast<float>(i * time_increment_s);
  }
}

}  // namespace legd::bag
