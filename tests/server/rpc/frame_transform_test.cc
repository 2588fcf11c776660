#include "server/rpc/frame_transform.h"

#include <cmath>

#include "gtest/gtest.h"
#include "proto/config_rules.h"

namespace legd::rpc {
namespace {

v1::RobotConfig Robot() {
  v1::DaemonConfig c;
  auto* r = c.mutable_robot();
  r->set_sensor_x_m(0.2);
  r->set_sensor_y_m(0.0);
  r->set_sensor_yaw_rad(M_PI);  // mounted facing backwards
  MaterializeDefaults(&c);
  return c.robot();
}

TEST(FrameTransformTest, SensorFrameIsTheIdentity) {
  FrameTransform t(Robot());
  const TargetFrame f = t.For(v1::FRAME_UNSPECIFIED, Rigid2{5, 5, 1});
  EXPECT_EQ(f.frame_id, "laser");
  double x, y;
  f.from_sensor.Apply(1, 2, &x, &y);
  EXPECT_DOUBLE_EQ(x, 1);
  EXPECT_DOUBLE_EQ(y, 2);
  EXPECT_DOUBLE_EQ(f.fixed_to_frame_yaw, -1);
}

TEST(FrameTransformTest, BaseFrameAppliesTheMounting) {
  FrameTransform t(Robot());
  const TargetFrame f = t.For(v1::FRAME_BASE, std::nullopt);
  EXPECT_EQ(f.frame_id, "base_link");
  double x, y;
  f.from_sensor.Apply(1, 0, &x, &y);  // 1 m ahead of a backwards sensor
  EXPECT_NEAR(x, 0.2 - 1, 1e-12);
  EXPECT_NEAR(y, 0, 1e-12);
}

TEST(FrameTransformTest, OdomFrameUsesTheSensorPoseAndVelocitiesStayOverGround) {
  FrameTransform t(Robot());
  const Rigid2 pose{10, -2, M_PI / 2};
  const TargetFrame f = t.For(v1::FRAME_ODOM, pose);
  EXPECT_EQ(f.frame_id, "odom");
  double x, y;
  f.from_sensor.Apply(1, 0, &x, &y);  // ahead of a sensor facing +y
  EXPECT_NEAR(x, 10, 1e-12);
  EXPECT_NEAR(y, -1, 1e-12);
  EXPECT_NEAR(f.fixed_to_frame_yaw, 0, 1e-12);
  // In the sensor frame, a walker going +x over ground moves to the right.
  const TargetFrame s = t.For(v1::FRAME_SENSOR, pose);
  double vx, vy;
  Rigid2{0, 0, s.fixed_to_frame_yaw}.Rotate(1, 0, &vx, &vy);
  EXPECT_NEAR(vx, 0, 1e-12);
  EXPECT_NEAR(vy, -1, 1e-12);
}

TEST(FrameTransformTest, OdomWithoutOdometryIsTheSensorFrameAndSaysSo) {
  FrameTransform t(Robot());
  const TargetFrame f = t.For(v1::FRAME_ODOM, std::nullopt);
  EXPECT_EQ(f.frame_id, "laser");
}

}  // namespace
}  // namespace legd::rpc
