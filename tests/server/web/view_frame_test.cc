#include "server/web/view_frame.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "google/protobuf/util/json_util.h"
#include "gtest/gtest.h"
#include "nlohmann/json.hpp"
#include "proto/config_rules.h"
#include "server/web/latency_window.h"

namespace legd::web {
namespace {

// The little-endian words of a packed field.
template <typename T>
std::vector<T> Unpack(const std::string& bytes) {
  std::vector<T> out(bytes.size() / 4);
  for (size_t i = 0; i < out.size(); ++i) {
    uint32_t u = 0;
    for (int k = 0; k < 4; ++k)
      u |= static_cast<uint32_t>(static_cast<uint8_t>(bytes[4 * i + k])) << (8 * k);
    std::memcpy(&out[i], &u, 4);
  }
  return out;
}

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
  pipeline::PipelineOutput out_;
  ViewInputs in_;
};

// A robot with a front and a back LiDAR: the frame's people are on the
// base (robot.sensor_* zero), its scan and clusters at their LiDAR's mount,
// and the other LiDAR's latest scan drawn too.
TEST_F(ViewFrameTest, EveryLidarsScanIsPlacedAtItsMount) {
  v1::DaemonConfig config;
  MaterializeDefaults(&config);  // the reference is the base
  in_.sensor = "back";
  in_.scan_frame_id = "back_laser";
  in_.scan_on_base = Rigid2{-0.3, 0, M_PI};
  LaserScan front;
  front.angle_min_rad = 0;
  front.angle_increment_rad = 1;
  front.range_max_m = 30;
  front.ranges_m = {1.0f};
  in_.other_scans.push_back({&front, 41, Rigid2{0.3, 0, 0}, "front", "front_laser"});
  const v1::ViewFrame f =
      BuildViewFrame(in_, rpc::FrameTransform(config.robot()), config.following());
  ASSERT_EQ(f.scans_size(), 2);
  EXPECT_EQ(f.scans(0).scan().frame_id(), "back_laser");
  EXPECT_EQ(f.scans(0).scan().sensor(), "back");
  EXPECT_EQ(f.scans(0).scan().scan_sequence(), 42u);
  EXPECT_DOUBLE_EQ(f.scans(0).on_base().x_m(), -0.3);
  EXPECT_DOUBLE_EQ(f.scans(0).on_base().yaw_rad(), M_PI);
  EXPECT_EQ(f.scans(1).scan().frame_id(), "front_laser");
  EXPECT_EQ(f.scans(1).scan().sensor(), "front");
  EXPECT_EQ(f.scans(1).scan().scan_sequence(), 41u) << "its own scan's sequence";
  EXPECT_DOUBLE_EQ(f.scans(1).on_base().x_m(), 0.3);
  EXPECT_EQ(Unpack<float>(f.scans(1).ranges()), std::vector<float>{1.0f});
  EXPECT_TRUE(f.scans(1).beam_cluster().empty()) << "the clusters are the back LiDAR's";
  EXPECT_NEAR(f.clusters().clusters(0).x_m(), 0.7, 1e-9) << "1 m behind the back LiDAR";
  EXPECT_EQ(f.clusters().sensor(), "back");
  EXPECT_NEAR(f.tracks().tracks(0).x_m(), 1.0, 1e-9) << "people are on the base already";
}

TEST_F(ViewFrameTest, ScanClustersAndTracksAreInTheBaseFrame) {
  // The sensor turned left by 90 degrees in the fixed frame.
  in_.sensor_pose = Rigid2{3, 4, M_PI / 2};
  const v1::ViewFrame f =
      BuildViewFrame(in_, rpc::FrameTransform(config_.robot()), config_.following());
  EXPECT_EQ(f.scan_sequence(), 42u);
  EXPECT_EQ(f.frame_id(), "base_link");
  ASSERT_EQ(f.scans_size(), 1);
  const v1::ViewScan& s = f.scans(0);
  EXPECT_EQ(s.scan().frame_id(), "laser");
  EXPECT_EQ(s.scan().ranges_m_size(), 0) << "packed in `ranges`";
  const std::vector<float> ranges = Unpack<float>(s.ranges());
  ASSERT_EQ(ranges.size(), 4u) << "every beam, as StreamScans sends it";
  EXPECT_EQ(ranges[0], 2.0f);
  EXPECT_TRUE(std::isnan(ranges[1]));
  EXPECT_EQ(ranges[3], 3.0f);
  EXPECT_DOUBLE_EQ(s.on_base().x_m(), 0.5) << "the LiDAR's mount";
  EXPECT_EQ(Unpack<int32_t>(s.beam_cluster()), (std::vector<int32_t>{-1, -1, 0, -1}))
      << "the beam behind belongs to cluster 0";
  EXPECT_DOUBLE_EQ(f.clusters().clusters(0).x_m(), -0.5);
  EXPECT_TRUE(f.clusters().clusters(0).is_leg());
  EXPECT_EQ(f.clusters().frame_id(), "base_link");
  const v1::Track& t = f.tracks().tracks(0);
  EXPECT_EQ(t.id(), 9u);
  EXPECT_DOUBLE_EQ(t.x_m(), 1.5);
  EXPECT_DOUBLE_EQ(t.y_m(), 1.0);
  // Walking +x over ground while the robot faces +y: to the robot's right.
  EXPECT_NEAR(t.vx_mps(), 0, 1e-9);
  EXPECT_NEAR(t.vy_mps(), -1, 1e-9);
  // The base in the fixed frame: 0.5 m behind the sensor along its heading.
  EXPECT_NEAR(f.pose().x_m(), 3, 1e-9);
  EXPECT_NEAR(f.pose().y_m(), 3.5, 1e-9);
  EXPECT_FALSE(f.status().has_mot());
  EXPECT_EQ(f.lock().state(), v1::LOCK_STATE_UNLOCKED);
  EXPECT_EQ(f.geometry().safe_distance_m(), 1.0);
}

TEST_F(ViewFrameTest, LockMotAndSetpoint) {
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
  scan_.intensities = {1, 2, 3, 4};
  const v1::ViewFrame f =
      BuildViewFrame(in_, rpc::FrameTransform(config_.robot()), config_.following());
  EXPECT_EQ(f.lock().state(), v1::LOCK_STATE_LOCKED);
  EXPECT_DOUBLE_EQ(f.lock().x_m(), 1.5);
  EXPECT_DOUBLE_EQ(f.lock().range_m(), 1.0);
  EXPECT_EQ(f.lock().displacement_gate_m(), 0.5);
  EXPECT_EQ(f.status().mot().matches(), 8u);
  EXPECT_DOUBLE_EQ(f.status().mot().mota(), 0.8);
  EXPECT_DOUBLE_EQ(f.status().mot().motp_m(), 0.1);
  EXPECT_EQ(f.setpoint().limit_reason(), v1::LIMIT_REASON_EMERGENCY_STOP);
  EXPECT_EQ(f.setpoint().frame_id(), "base_link");
  EXPECT_EQ(f.scans(0).scan().intensities_size(), 0) << "the page draws no intensities";
}

// What the page reads: proto field names, enums by name, ids as strings,
// zeros present, packed words in base64; and it parses back to the same
// frame.
TEST_F(ViewFrameTest, JsonIsTheProtoMapping) {
  const v1::ViewFrame f =
      BuildViewFrame(in_, rpc::FrameTransform(config_.robot()), config_.following());
  const std::string text = ViewFrameJson(f);
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j["scan_sequence"], "42");
  EXPECT_EQ(j["tracks"]["tracks"][0]["id"], "9");
  EXPECT_EQ(j["tracks"]["tracks"][0]["state"], "TRACK_STATE_CONFIRMED");
  EXPECT_DOUBLE_EQ(j["tracks"]["tracks"][0]["x_m"].get<double>(), 1.5);
  EXPECT_EQ(j["lock"]["state"], "LOCK_STATE_UNLOCKED");
  EXPECT_EQ(j["lock"]["track_id"], "0") << "a zero is printed, not left out";
  EXPECT_EQ(j["lock"]["following_enabled"], false);
  EXPECT_EQ(j["scans"][0]["scan"]["ranges_m"], nlohmann::json::array());
  // {2, NaN, 1, 3} as float32: 00000040 0000c07f 0000803f 00004040.
  EXPECT_EQ(j["scans"][0]["ranges"], "AAAAQAAAwH8AAIA/AABAQA==");
  EXPECT_FALSE(j["status"].contains("mot")) << "no ground truth";
  v1::ViewFrame back;
  ASSERT_TRUE(google::protobuf::util::JsonStringToMessage(text, &back).ok());
  EXPECT_EQ(back.SerializeAsString(), f.SerializeAsString());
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
