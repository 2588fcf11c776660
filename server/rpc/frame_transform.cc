#include "server/rpc/frame_transform.h"

#include <cmath>

namespace legd::rpc {

FrameTransform::FrameTransform(const v1::RobotConfig& robot) : robot_(robot) {}

Rigid2 FrameTransform::SensorOnBase(const v1::RobotConfig& robot) {
  return Rigid2{robot.sensor_x_m(), robot.sensor_y_m(), robot.sensor_yaw_rad()};
}

int FrameTransform::Index(v1::CoordinateFrame frame) {
  switch (frame) {
    case v1::FRAME_BASE:
      return 1;
    case v1::FRAME_ODOM:
      return 2;
    default:
      return 0;
  }
}

v1::CoordinateFrame FrameTransform::FromIndex(int index) {
  switch (index) {
    case 1:
      return v1::FRAME_BASE;
    case 2:
      return v1::FRAME_ODOM;
    default:
      return v1::FRAME_SENSOR;
  }
}

TargetFrame FrameTransform::For(v1::CoordinateFrame frame, const std::optional<Rigid2>& sensor,
                                const Rigid2& on_base, const std::string& sensor_frame_id) const {
  // Sensor yaw in the fixed frame: velocities over ground come in the fixed
  // frame and are turned into the sensor's axes first.
  const double sensor_yaw = sensor ? sensor->yaw : 0.0;
  TargetFrame t;
  switch (Index(frame)) {
    case 1:
      t.from_sensor = on_base;
      t.frame_id = robot_.base_frame_id();
      break;
    case 2:
      if (sensor) {
        t.from_sensor = Rigid2{sensor->x, sensor->y, sensor->yaw};
        t.frame_id = robot_.odom_frame_id();
      } else {
        t.frame_id = sensor_frame_id;
      }
      break;
    default:
      t.frame_id = sensor_frame_id;
      break;
  }
  t.fixed_to_frame_yaw = t.from_sensor.yaw - sensor_yaw;
  return t;
}

void TargetInSensorFrame(const following::LockStatus& lock, const std::optional<Rigid2>& sensor,
                         double* x, double* y) {
  if (lock.state == following::LockState::kLocked) {
    *x = lock.sensor_x;
    *y = lock.sensor_y;
    return;
  }
  // OCCLUDED: where it should be by now; SEARCHING: where it was last
  // expected.
  const Rigid2 p = sensor.value_or(Rigid2{});
  Rigid2{0, 0, -p.yaw}.Rotate(lock.predicted_x - p.x, lock.predicted_y - p.y, x, y);
}

}  // namespace legd::rpc
