#include "server/recording/foxglove_frames.h"

#include <cmath>

#include "gtest/gtest.h"

namespace legd::recording {
namespace {

TEST(FoxgloveFramesTest, TheTargetIsDrawnOnlyWhileTheLockPlacesIt) {
  v1::TargetLock lock;
  lock.set_frame_id("base_link");
  lock.set_track_id(4);
  lock.set_x_m(1.5);
  for (auto state : {v1::LOCK_STATE_UNLOCKED, v1::LOCK_STATE_LOST}) {
    lock.set_state(state);
    const auto u = FoxgloveTarget(lock);
    EXPECT_EQ(u.deletions_size(), 1) << "clears what the last lock drew";
    EXPECT_EQ(u.entities_size(), 0);
  }
  lock.set_state(v1::LOCK_STATE_LOCKED);
  const auto locked = FoxgloveTarget(lock);
  ASSERT_EQ(locked.entities_size(), 1);
  EXPECT_DOUBLE_EQ(locked.entities(0).cylinders(0).pose().position().x(), 1.5);
  EXPECT_EQ(locked.entities(0).texts(0).text(), "LOCKED 4");
  lock.set_state(v1::LOCK_STATE_SEARCHING);
  const auto searching = FoxgloveTarget(lock);
  EXPECT_EQ(searching.entities(0).texts(0).text(), "SEARCHING 4");
  EXPECT_NE(searching.entities(0).cylinders(0).color().g(),
            locked.entities(0).cylinders(0).color().g());
}

TEST(FoxgloveFramesTest, TheStopZoneIsRedWhileTheRobotIsHeld) {
  v1::VelocitySetpoint sp;
  sp.set_frame_id("base_link");
  const auto held = FoxgloveStopZone(sp, 0.45);
  ASSERT_EQ(held.entities_size(), 1);
  EXPECT_DOUBLE_EQ(held.entities(0).cylinders(0).size().x(), 0.9);
  EXPECT_GT(held.entities(0).cylinders(0).color().r(), 0.5);
  sp.set_angular_radps(0.3);
  EXPECT_LT(FoxgloveStopZone(sp, 0.45).entities(0).cylinders(0).color().r(), 0.5);
}

TEST(FoxgloveFramesTest, ClustersArePaintedByWhetherTheyAreLegs) {
  v1::LegClusterFrame f;
  f.set_frame_id("laser");
  auto* leg = f.add_clusters();
  leg->set_is_leg(true);
  leg->set_width_m(0.12);
  auto* post = f.add_clusters();
  post->set_id(1);
  post->set_width_m(0.01);
  const auto u = FoxgloveClusters(f);
  ASSERT_EQ(u.entities_size(), 2);
  EXPECT_EQ(u.entities(1).id(), "cluster/1");
  EXPECT_DOUBLE_EQ(u.entities(0).cylinders(0).size().x(), 0.12);
  EXPECT_DOUBLE_EQ(u.entities(1).cylinders(0).size().x(), 0.05);  // drawn at least 5 cm wide
  EXPECT_NE(u.entities(0).cylinders(0).color().b(), u.entities(1).cylinders(0).color().b());
}

TEST(FoxgloveFramesTest, ALaserScanSpansItsBeams) {
  v1::Scan s;
  s.set_frame_id("front");
  s.set_angle_min_rad(-M_PI);
  s.set_angle_increment_rad(M_PI / 180);
  for (int i = 0; i < 360; ++i) s.add_ranges_m(1.0f);
  const auto fox = FoxgloveLaserScan(s);
  EXPECT_EQ(fox.frame_id(), "front");
  EXPECT_NEAR(fox.end_angle(), M_PI - M_PI / 180, 1e-12);
  EXPECT_EQ(fox.ranges_size(), 360);
  EXPECT_DOUBLE_EQ(fox.pose().orientation().w(), 1.0);
}

}  // namespace
}  // namespace legd::recording
