// The stop zone's geometry: how far a circular footprint travels along an
// arc before it touches a scan point.

#include "server/following/swept_path.h"

#include <cmath>
#include <vector>

#include "gtest/gtest.h"
#include "tests/server/perception/perception_test_util.h"

namespace legd::following {
namespace {

// A full-circle scan (1° beams) with returns at the given points.
LaserScan ScanOf(const std::vector<std::pair<double, double>>& points) {
  LaserScan s = perception::testing::EmptyScan(360, -M_PI, 2 * M_PI / 360);
  for (auto [x, y] : points) {
    const int beam = static_cast<int>(std::lround((std::atan2(y, x) - s.angle_min_rad) /
                                                  s.angle_increment_rad)) %
                     360;
    s.ranges_m[beam] = static_cast<float>(std::hypot(x, y));
  }
  return s;
}

constexpr double kClearance = 0.45;

TEST(SweptPathTest, StraightAheadStopsAtTheClearanceCircle) {
  const SweptPath p(ScanOf({{2.0, 0.0}}), kClearance, 5, std::nullopt, 0);
  EXPECT_NEAR(p.FreeLength(0, true), 2.0 - kClearance, 0.01);
  // Backwards the point is behind: nothing in the way.
  EXPECT_TRUE(std::isinf(p.FreeLength(0, false)));
  // Off to the side by more than the clearance: it is passed.
  const SweptPath side(ScanOf({{2.0, 0.6}}), kClearance, 5, std::nullopt, 0);
  EXPECT_TRUE(std::isinf(side.FreeLength(0, true)));
  // Within the clearance sideways: touched where the circle meets it.
  const SweptPath near(ScanOf({{2.0, 0.3}}), kClearance, 5, std::nullopt, 0);
  EXPECT_NEAR(near.FreeLength(0, true), 2.0 - std::sqrt(kClearance * kClearance - 0.09), 0.03);
}

TEST(SweptPathTest, AnArcAvoidsAPostStraightAheadAndMeetsOneOnItsWay) {
  const SweptPath post(ScanOf({{1.5, 0.0}}), kClearance, 5, std::nullopt, 0);
  EXPECT_LT(post.FreeLength(0, true), 1.1);
  // A left turn of radius 0.8 m never comes within 0.45 m of a post 1.5 m ahead.
  EXPECT_TRUE(std::isinf(post.FreeLength(1.0 / 0.8, true)));
  EXPECT_TRUE(std::isinf(post.FreeLength(-1.0 / 0.8, true)));
  // A post on the left-turn circle of radius 1 m, a quarter turn on: the
  // centre meets its clearance circle 2·asin(0.45 / 2) short of it.
  const SweptPath on_arc(ScanOf({{1.0, 1.0}}), kClearance, 5, std::nullopt, 0);
  const double expected = (M_PI / 2 - 2 * std::asin(kClearance / 2)) * 1.0;
  EXPECT_NEAR(on_arc.FreeLength(1.0, true), expected, 0.03);
  // The right turn goes away from it.
  EXPECT_TRUE(std::isinf(on_arc.FreeLength(-1.0, true)));
}

TEST(SweptPathTest, APointAlreadyInsideBlocksOnlyMotionTowardsIt) {
  const SweptPath p(ScanOf({{0.3, 0.1}}), kClearance, 5, std::nullopt, 0);
  EXPECT_EQ(p.FreeLength(0, true), 0);
  EXPECT_TRUE(std::isinf(p.FreeLength(0, false)));  // backing away
  // Turned in place to face away, straight ahead is free.
  EXPECT_TRUE(std::isinf(p.FreeLength(0, true, M_PI)));
}

TEST(SweptPathTest, ReversingAndTheTargetsLegs) {
  const SweptPath wall_behind(ScanOf({{-1.0, 0.0}, {-1.0, 0.2}, {-1.0, -0.2}}), kClearance, 5,
                              std::nullopt, 0);
  EXPECT_TRUE(wall_behind.sees_behind());
  EXPECT_NEAR(wall_behind.FreeLength(0, false), 1.0 - kClearance, 0.05);
  // Points near the ignored position (the target's legs) are not obstacles.
  const SweptPath legs(ScanOf({{1.0, 0.05}, {1.0, -0.05}}), kClearance, 5, std::make_pair(1.0, 0.0),
                       0.35);
  EXPECT_TRUE(std::isinf(legs.FreeLength(0, true)));
  // A scanner that covers only the front half never sees behind.
  LaserScan front = ScanOf({});
  front.angle_min_rad = -M_PI / 2;
  front.angle_increment_rad = M_PI / 180;
  front.ranges_m.assign(181, INFINITY);
  EXPECT_FALSE(SweptPath(front, kClearance, 5, std::nullopt, 0).sees_behind());
}

// A beam with no usable return is unknown, never free: it blocks motion
// towards it at once, and nothing else. No return within range (+inf) is
// free space.
TEST(SweptPathTest, ABeamWithoutAUsableReturnBlocksMotionTowardsIt) {
  for (const float unknown : {std::nanf(""), 0.01f /* below range_min */, -INFINITY}) {
    LaserScan s = ScanOf({});
    s.ranges_m[180] = unknown;  // straight ahead
    const SweptPath p(s, kClearance, 5, std::nullopt, 0);
    EXPECT_LT(p.FreeLength(0, true), 0.01) << unknown;
    EXPECT_TRUE(std::isinf(p.FreeLength(0, false))) << "backing away from it is free; " << unknown;
    EXPECT_TRUE(std::isinf(p.FreeLength(0, true, M_PI / 2)))
        << "so is driving off sideways; " << unknown;
  }
  // A lost packet's worth of beams (33°) to the front left, from a LiDAR
  // mounted ahead of the base: the robot may not drive into the gap.
  LaserScan gap = ScanOf({});
  for (int b = 180; b < 213; ++b) gap.ranges_m[b] = std::nanf("");
  const SweptPath p(gap, kClearance, 5, std::nullopt, 0, Rigid2{0.2, 0, 0});
  EXPECT_LT(p.FreeLength(0, true), 0.01);
  EXPECT_TRUE(std::isinf(p.FreeLength(0, false)));
  EXPECT_TRUE(std::isinf(SweptPath(ScanOf({}), kClearance, 5, std::nullopt, 0).FreeLength(0, true)))
      << "+inf everywhere: nothing within range";
}

// The footprint is round the base origin, not the LiDAR: scan points are
// taken onto the base by the mounting pose.
TEST(SweptPathTest, TheMountingPoseTakesScanPointsOntoTheBase) {
  // 0.3 m ahead of the base: a post 1 m ahead of the LiDAR is 1.3 m ahead
  // of the footprint's centre.
  const SweptPath ahead(ScanOf({{1.0, 0.0}}), kClearance, 5, std::nullopt, 0, Rigid2{0.3, 0, 0});
  EXPECT_NEAR(ahead.FreeLength(0, true), 1.3 - kClearance, 0.01);
  // Looking backwards from 0.2 m behind the base: 1 m ahead of the LiDAR
  // is 1.2 m behind the robot.
  const SweptPath back(ScanOf({{1.0, 0.0}}), kClearance, 5, std::nullopt, 0, Rigid2{-0.2, 0, M_PI});
  EXPECT_TRUE(std::isinf(back.FreeLength(0, true)));
  EXPECT_NEAR(back.FreeLength(0, false), 1.2 - kClearance, 0.01);
  // A LiDAR that covers only its own front half sees behind the robot when
  // it faces backwards, and not ahead of it.
  LaserScan half = ScanOf({});
  half.angle_min_rad = -M_PI / 2;
  half.angle_increment_rad = M_PI / 180;
  half.ranges_m.assign(181, INFINITY);
  EXPECT_TRUE(SweptPath(half, kClearance, 5, std::nullopt, 0, Rigid2{0, 0, M_PI}).sees_behind());
  // The target's legs to ignore are given on the base too.
  const SweptPath legs(ScanOf({{1.0, 0.05}, {1.0, -0.05}}), kClearance, 5, std::make_pair(1.3, 0.0),
                       0.35, Rigid2{0.3, 0, 0});
  EXPECT_TRUE(std::isinf(legs.FreeLength(0, true)));
}

// A front-facing and a back-facing LiDAR with 180° each (a robot with two):
// the stop zone is both their points, each taken onto the base at its mount.
LaserScan HalfScanOf(const std::vector<std::pair<double, double>>& points) {
  LaserScan s = perception::testing::EmptyScan(181, -M_PI / 2, M_PI / 180);
  for (auto [x, y] : points) {
    const int beam =
        static_cast<int>(std::lround((std::atan2(y, x) - s.angle_min_rad) / s.angle_increment_rad));
    s.ranges_m[beam] = static_cast<float>(std::hypot(x, y));
  }
  return s;
}

TEST(SweptPathTest, SeveralLidarsEachAtItsMountMakeOneStopZone) {
  const Rigid2 front_mount{0.3, 0, 0}, back_mount{-0.3, 0, M_PI};
  // A post 2 m ahead of the base, seen by the front LiDAR 1.7 m ahead of it;
  // a wall 1.5 m behind the base, seen by the back LiDAR 1.2 m ahead of it.
  const LaserScan front = HalfScanOf({{1.7, 0}});
  const LaserScan back = HalfScanOf({{1.2, 0}});
  const SweptPath both({MountedScan{&front, front_mount}, MountedScan{&back, back_mount}},
                       kClearance, 5, std::nullopt, 0);
  EXPECT_NEAR(both.FreeLength(0, true), 2.0 - kClearance, 0.01);
  EXPECT_NEAR(both.FreeLength(0, false), 1.5 - kClearance, 0.01);
  EXPECT_TRUE(both.sees_behind());
  // The front LiDAR alone cannot see behind: reversing is not allowed.
  const SweptPath front_only({MountedScan{&front, front_mount}}, kClearance, 5, std::nullopt, 0);
  EXPECT_FALSE(front_only.sees_behind());
  EXPECT_NEAR(front_only.FreeLength(0, true), 2.0 - kClearance, 0.01);
}

}  // namespace
}  // namespace legd::following
