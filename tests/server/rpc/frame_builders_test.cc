#include "server/rpc/frame_builders.h"

#include <cmath>
#include <limits>

#include "gtest/gtest.h"

namespace legd::rpc {
namespace {

v1::RobotConfig Robot() {
  v1::RobotConfig robot;
  robot.set_sensor_x_m(0.5);  // the LiDAR 0.5 m ahead of the base
  robot.set_sensor_frame_id("laser");
  robot.set_base_frame_id("base_link");
  robot.set_odom_frame_id("odom");
  return robot;
}

TEST(FrameBuildersTest, ScanKeepsNoEchoApartFromMissingReadings) {
  LaserScan scan;
  scan.acquisition_time = absl::FromUnixSeconds(100);
  scan.angle_min_rad = -1;
  scan.angle_increment_rad = 0.5;
  scan.range_max_m = 30;
  const float inf = std::numeric_limits<float>::infinity();
  scan.ranges_m = {1.0f, inf, -inf, std::nanf("")};
  scan.beam_time_offset_s = {0, 0.01, 0.02, 0.03};
  v1::Scan m;
  BuildScan(scan, 7, 1234, "laser", &m);
  EXPECT_EQ(m.scan_sequence(), 7u);
  EXPECT_EQ(m.scan_number(), 1234u);
  EXPECT_EQ(m.frame_id(), "laser");
  EXPECT_EQ(m.acquisition_time().seconds(), 100);
  ASSERT_EQ(m.ranges_m_size(), 4);
  EXPECT_EQ(m.ranges_m(0), 1.0f);
  EXPECT_EQ(m.ranges_m(1), inf) << "no echo: free space";
  EXPECT_TRUE(std::isnan(m.ranges_m(2))) << "-inf is no reading";
  EXPECT_TRUE(std::isnan(m.ranges_m(3)));
  EXPECT_FLOAT_EQ(m.scan_duration_s(), 0.03f) << "the last beam's offset";
  EXPECT_EQ(m.sequence(), 0u) << "the topic's to set";
}

TEST(FrameBuildersTest, ClustersKeepTheirIndexWhenOnlyLegsAreAsked) {
  LaserScan scan;
  std::vector<perception::LegCandidate> clusters(3);
  for (int i = 0; i < 3; ++i) {
    clusters[i].cluster.mean_x = i;
    clusters[i].cluster.points.push_back({10 * i, 1.0f, static_cast<double>(i), 0.0});
    clusters[i].score.is_leg = i != 1;
  }
  const FrameTransform transform(Robot());
  v1::LegClusterFrame m;
  BuildClusterFrame(scan, 3, clusters, transform.For(v1::FRAME_BASE, std::nullopt),
                    /*legs_only=*/true, "front", &m);
  ASSERT_EQ(m.clusters_size(), 2);
  EXPECT_EQ(m.clusters(1).id(), 2u) << "the scan's index, not the position in the frame";
  EXPECT_EQ(m.clusters(1).first_index(), 20u);
  EXPECT_DOUBLE_EQ(m.clusters(1).x_m(), 2.5) << "in the base frame";
  EXPECT_EQ(m.frame_id(), "base_link");
  EXPECT_EQ(m.sensor(), "front");
}

TEST(FrameBuildersTest, TracksFilteredAndRotatedIntoTheFrame) {
  PeopleAfterScan after;
  after.pose = Rigid2{0, 0, M_PI / 2};  // the sensor faces +y over ground
  tracking::TrackedPerson p;
  p.id = 4;
  p.sensor_x = 2;
  p.vx = 1;  // over ground
  p.state = tracking::PersonState::kOccluded;
  after.people.push_back(p);
  const FrameTransform transform(Robot());
  TrackFilter base;
  base.frame = v1::FRAME_BASE;
  v1::TrackFrame m;
  BuildTrackFrame(transform, after, base, &m);
  ASSERT_EQ(m.tracks_size(), 1);
  EXPECT_DOUBLE_EQ(m.tracks(0).x_m(), 2.5);
  EXPECT_NEAR(m.tracks(0).vy_mps(), -1, 1e-12) << "+x over ground is the robot's right";
  EXPECT_EQ(m.tracks(0).state(), v1::TRACK_STATE_OCCLUDED);
  EXPECT_DOUBLE_EQ(m.tracks(0).range_m(), 2) << "from the sensor";
  base.confirmed_only = true;
  v1::TrackFrame confirmed;
  BuildTrackFrame(transform, after, base, &confirmed);
  EXPECT_EQ(confirmed.tracks_size(), 0);
}

TEST(FrameBuildersTest, LockPlacesTheTargetOnlyWhileItHasOne) {
  following::LockSnapshot s;
  s.lock.state = following::LockState::kUnlocked;
  s.lock.sensor_x = 3;
  const FrameTransform transform(Robot());
  const LockGates gates{0.7, 0.4};
  v1::TargetLock unlocked;
  BuildTargetLock(s, transform, v1::FRAME_BASE, gates, &unlocked);
  EXPECT_EQ(unlocked.state(), v1::LOCK_STATE_UNLOCKED);
  EXPECT_EQ(unlocked.x_m(), 0);
  EXPECT_EQ(unlocked.range_m(), 0);
  EXPECT_EQ(unlocked.displacement_gate_m(), 0.4) << "the gates show in every state";
  EXPECT_FALSE(unlocked.has_last_event());

  s.lock.state = following::LockState::kLocked;
  s.lock.track_id = 5;
  s.last_event = following::LockEvent{following::LockEvent::Kind::kLocked, 5, 0, "nearest"};
  s.event_count = 2;
  s.following_enabled = true;
  v1::TargetLock locked;
  BuildTargetLock(s, transform, v1::FRAME_BASE, gates, &locked);
  EXPECT_EQ(locked.track_id(), 5u);
  EXPECT_DOUBLE_EQ(locked.x_m(), 3.5);
  EXPECT_DOUBLE_EQ(locked.range_m(), 3);
  EXPECT_EQ(locked.bearing_rate_gate_radps(), 0.7);
  EXPECT_EQ(locked.last_event().number(), 2u);
  EXPECT_EQ(locked.last_event().kind(), v1::LOCK_EVENT_KIND_LOCKED);
  EXPECT_FALSE(locked.last_event().has_prediction_distance_m()) << "not judged";
  EXPECT_TRUE(locked.following_enabled());
}

TEST(FrameBuildersTest, SetpointInTheBaseFrame) {
  following::VelocitySetpoint sp;
  sp.scan_sequence = 9;
  sp.linear_mps = 0.4;
  sp.limit_reason = following::LimitReason::kSlowDown;
  v1::VelocitySetpoint m;
  BuildSetpoint(sp, "base_link", &m);
  EXPECT_EQ(m.scan_sequence(), 9u);
  EXPECT_EQ(m.frame_id(), "base_link");
  EXPECT_EQ(m.linear_mps(), 0.4);
  EXPECT_EQ(m.limit_reason(), v1::LIMIT_REASON_SLOW_DOWN);
}

TEST(FrameBuildersTest, InfiniteTimesAreUnset) {
  EXPECT_EQ(ToProtoTime(absl::InfinitePast()).seconds(), 0);
  EXPECT_EQ(ToProtoTime(absl::InfiniteFuture()).seconds(), 0);
  EXPECT_EQ(ToProtoTime(absl::FromUnixMillis(1500)).nanos(), 500000000);
}

}  // namespace
}  // namespace legd::rpc
