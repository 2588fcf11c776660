#pragma once

#include <optional>
#include <string>

#include "base/rigid2.h"
#include "legd/v1/config.pb.h"
#include "legd/v1/streams.pb.h"
#include "server/following/target_lock.h"
#include "server/tracking/people_tracker.h"

namespace legd::rpc {

// Where a client wants positions: the transform from the scan's sensor
// frame into the requested frame, and that frame's name.
struct TargetFrame {
  Rigid2 from_sensor;
  // Rotation from the tracker's fixed frame into the requested frame, for
  // velocities over ground.
  double fixed_to_frame_yaw = 0;
  std::string frame_id;
};

// The frames of the API (streams.proto CoordinateFrame) for one scan, from
// the configured sensor mounting and the sensor's pose in the fixed frame
// (none: the source has no odometry and the fixed frame is the sensor's).
class FrameTransform {
 public:
  explicit FrameTransform(const v1::RobotConfig& robot);
  // The LiDAR's mounting pose on the base (robot.sensor_*).
  static Rigid2 SensorOnBase(const v1::RobotConfig& robot);

  TargetFrame For(v1::CoordinateFrame frame, const std::optional<Rigid2>& sensor) const {
    return For(frame, sensor, SensorOnBase(robot_), robot_.sensor_frame_id());
  }
  // For a LiDAR other than the configured one (a robot with several): at
  // `on_base`, its frame called `sensor_frame_id`.
  TargetFrame For(v1::CoordinateFrame frame, const std::optional<Rigid2>& sensor,
                  const Rigid2& on_base, const std::string& sensor_frame_id) const;

  const std::string& sensor_frame_id() const { return robot_.sensor_frame_id(); }
  const std::string& base_frame_id() const { return robot_.base_frame_id(); }

  // FRAME_UNSPECIFIED is FRAME_SENSOR; 0, 1, 2 for sensor, base, odom.
  static int Index(v1::CoordinateFrame frame);
  static v1::CoordinateFrame FromIndex(int index);

 private:
  const v1::RobotConfig robot_;
};

// The locked target in the scan's sensor frame: measured while LOCKED, else
// the fixed-frame prediction seen from the sensor's pose (none: the fixed
// frame is the sensor's). For LOCKED and OCCLUDED locks.
void TargetInSensorFrame(const following::LockStatus& lock, const std::optional<Rigid2>& sensor,
                         double* x, double* y);

}  // namespace legd::rpc
