#include "server/web/view_frame.h"

#include <cmath>

#include "gtest/gtest.h"
#include "proto/config_rules.h"
#include "server/web/latency_window.h"

namespace legd::web {
namespace {

class ViewFrameTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config_.mutable_robot()->set_sensor_x_m(0.5);  // LiDAR 0.5 m ahead of the base
    MaterializeDefaults(&config_);
    scan_.angle_min_rad = 0;
    scan_.angle_increment_rad = M_PI / 2;
    scan_.range_max_m = 30;
    scan_.ranges_m = {2.0f, std::nanf(""), 1.0f, 3.0f};  // ahead, -, behind, right
    perception::LegCandidate c;
    c.cluster.points.push_back({2, 1.0f, -1.0, 0.0});  // the beam behind
    c.cluster.mean_x = -1.0;
    c.score.score = 0.8;
    c.score.is_leg = true;
    out_.clusters.push_back(c);
    tracking::TrackedPerson p;
    p.id = 9;
    p.state = tracking::PersonState::kConfirmed;
    p.sensor_x = 1.0;
    p.sensor_y = 1.0;
    p.vx = 1.0;  // over ground, fixed frame
    out_.people.push_back(p);
    in_.scan = &scan_;
    in_.out = &out_;
    in_.scan_sequence = 42;
  }
  v1::DaemonConfig config_;
  LaserScan scan_;
  PipelineOutput out_;
  ViewInputs in_;
};

// A robot with a front and a back LiDAR: the frame's people are on the
// base (robot.sensor_* zero), its scan and clusters at their LiDAR's mount,
// and the other LiDAR's latest points drawn too.
TEST_F(ViewFrameTest, EveryLidarsPointsAreDrawnAtItsMount) {
  v1::DaemonConfig config;
  MaterializeDefaults(&config);              // the reference is the base
  in_.scan_on_base = Rigid2{-0.3, 0, M_PI};  // this scan: the back LiDAR's
  LaserScan front;
  front.angle_min_rad = 0;
  front.angle_increment_rad = 1;
  front.range_max_m = 30;
  front.ranges_m = {1.0f};
  in_.other_scans.push_back({&front, Rigid2{0.3, 0, 0}});
  const auto j = BuildViewFrame(in_, rpc::FrameTransform(config.robot()), config.following());
  const auto& px = j["points"]["x"];
  ASSERT_EQ(px.size(), 4u);
  EXPECT_NEAR(px[0].get<double>(), -2.3, 1e-9) << "2 m ahead of the back LiDAR";
  EXPECT_NEAR(px[3].get<double>(), 1.3, 1e-9) << "the front LiDAR's point";
  EXPECT_EQ(j["points"]["cluster"][3], -1);
  EXPECT_NEAR(j["clusters"][0]["x"].get<double>(), 0.7, 1e-9) << "1 m behind the back LiDAR";
  EXPECT_NEAR(j["tracks"][0]["x"].get<double>(), 1.0, 1e-9) << "people are on the base already";
}

TEST_F(ViewFrameTest, PointsClustersAndTracksAreInTheBaseFrame) {
  // The sensor turned left by 90 degrees in the fixed frame.
  in_.sensor_pose = Rigid2{3, 4, M_PI / 2};
  const auto j = BuildViewFrame(in_, rpc::FrameTransform(config_.robot()), config_.following());
  EXPECT_EQ(j["scan_sequence"], 42);
  EXPECT_EQ(j["frame_id"], "base_link");
  const auto& px = j["points"]["x"];
  ASSERT_EQ(px.size(), 3u) << "the NaN beam is no point";
  EXPECT_DOUBLE_EQ(px[0].get<double>(), 2.5);   // 2 m ahead of the sensor
  EXPECT_DOUBLE_EQ(px[1].get<double>(), -0.5);  // 1 m behind it
  EXPECT_EQ(j["points"]["cluster"][0], -1);
  EXPECT_EQ(j["points"]["cluster"][1], 0) << "the beam behind belongs to cluster 0";
  EXPECT_DOUBLE_EQ(j["clusters"][0]["x"].get<double>(), -0.5);
  EXPECT_TRUE(j["clusters"][0]["is_leg"].get<bool>());
  const auto& t = j["tracks"][0];
  EXPECT_EQ(t["id"], 9);
  EXPECT_DOUBLE_EQ(t["x"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(t["y"].get<double>(), 1.0);
  // Walking +x over ground while the robot faces +y: to the robot's right.
  EXPECT_NEAR(t["vx"].get<double>(), 0, 1e-3);
  EXPECT_NEAR(t["vy"].get<double>(), -1, 1e-3);
  // The base in the fixed frame: 0.5 m behind the sensor along its heading.
  EXPECT_NEAR(j["pose"]["x"].get<double>(), 3, 1e-3);
  EXPECT_NEAR(j["pose"]["y"].get<double>(), 3.5, 1e-3);
  EXPECT_TRUE(j["status"]["mot"].is_null());
  EXPECT_EQ(j["lock"]["state"], "UNLOCKED");
  EXPECT_EQ(j["geometry"]["safe_distance_m"], 1.0);
}

TEST_F(ViewFrameTest, LockAndMotWhenThereAreSome) {
  in_.lock.lock.state = following::LockState::kLocked;
  in_.lock.lock.track_id = 9;
  in_.lock.lock.sensor_x = 1.0;
  in_.lock.lock.sensor_y = 0.0;
  evaluation::MotSummary m;
  m.ground_truth = 10;
  m.matches = 8;
  m.misses = 2;
  m.distance_sum = 0.8;
  in_.mot = m;
  in_.setpoint.limit_reason = following::LimitReason::kEmergencyStop;
  const auto j = BuildViewFrame(in_, rpc::FrameTransform(config_.robot()), config_.following());
  EXPECT_EQ(j["lock"]["state"], "LOCKED");
  EXPECT_DOUBLE_EQ(j["lock"]["x"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["lock"]["range_m"].get<double>(), 1.0);
  EXPECT_EQ(j["lock"]["displacement_gate_m"], 0.5);
  EXPECT_DOUBLE_EQ(j["status"]["mot"]["mota"].get<double>(), 0.8);
  EXPECT_DOUBLE_EQ(j["status"]["mot"]["motp_m"].get<double>(), 0.1);
  EXPECT_EQ(j["setpoint"]["limit_reason"], "EMERGENCY_STOP");
}

TEST(LatencyWindowTest, QuantilesOfTheLastValues) {
  LatencyWindow w(100);
  EXPECT_EQ(w.Quantile(0.5), 0);
  for (int i = 1; i <= 300; ++i) w.Add(i);  // keeps 201..300
  EXPECT_EQ(w.Quantile(0.5), 251);
  EXPECT_EQ(w.Quantile(0.99), 300);
  EXPECT_EQ(w.Quantile(0), 201);
}

}  // namespace
}  // namespace legd::web
